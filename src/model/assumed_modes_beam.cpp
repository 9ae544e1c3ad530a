#include "rotorbeam/model/assumed_modes_beam.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

AssumedModesBeam::AssumedModesBeam(const Parameters& parameters,
                                   std::shared_ptr<const AerodynamicModel> aerodynamics,
                                   int num_modes, int num_output_stations)
    : HubBeamSystem(parameters, std::move(aerodynamics)),
      num_output_stations_(num_output_stations) {
  if (num_modes < 1 || num_modes > kMaxModes) {
    throw InputError("discretization.modes = " + std::to_string(num_modes) +
                     ": must be between 1 and " + std::to_string(kMaxModes));
  }
  if (num_output_stations < 2) {
    throw InputError("discretization.nodes = " + std::to_string(num_output_stations) +
                     ": assumed modes need at least 2 output stations");
  }
  const int n = num_modes;
  num_coordinates_ = n;
  const double length = parameters_.length;
  const double rho_a = parameters_.mass_per_length();
  const double ei = parameters_.bending_stiffness();
  const double radius = parameters_.hub_radius;
  for (int i = 1; i <= n; ++i) modes_.emplace_back(i, length);
  if (parameters_.sections) {
    set_up_nonuniform();
  } else {
    // Constant integrals: panels a sixth of the shortest half-wavelength or finer.
    const double highest_beta_l = modes_.back().beta() * length;
    fine_rule_ = composite_gauss_legendre(8 + 2 * static_cast<int>(std::ceil(highest_beta_l)), 16,
                                          0.0, length);
    const Eigen::Index fine_size = fine_rule_.points.size();
    Eigen::MatrixXd fine_values(fine_size, n), fine_curvatures(fine_size, n),
        fine_slopes(fine_size, n);
    for (Eigen::Index q = 0; q < fine_size; ++q) {
      for (int i = 0; i < n; ++i) {
        const ModeShapeValue shape = modes_[i].evaluate(fine_rule_.points[q]);
        fine_values(q, i) = shape.value;
        fine_curvatures(q, i) = shape.curvature;
        fine_slopes(q, i) = shape.slope;
      }
    }
    const auto& w = fine_rule_.weights;
    const Eigen::ArrayXd arms = radius + fine_rule_.points.array();
    modal_mass_ = rho_a * fine_values.transpose() * w.asDiagonal() * fine_values;
    stiffness_dense_ = ei * fine_curvatures.transpose() * w.asDiagonal() * fine_curvatures;
    mass_coupling_ = rho_a * fine_values.transpose() * w;
    moment_coupling_ = rho_a * fine_values.transpose() * (w.array() * arms).matrix();
    beam_rotary_inertia_ = rho_a * (w.array() * arms.square()).sum();
    if (parameters_.centrifugal_stiffening) {
      // G_ik = ∫ N Φ_i' Φ_k' dx (D60): the Galerkin form of −(N v')', no boundary term as
      // N(L) = 0.
      Eigen::VectorXd tension(fine_size);
      for (Eigen::Index q = 0; q < fine_size; ++q)
        tension[q] = w[q] * tension_function(fine_rule_.points[q]);
      centrifugal_stiffness_ = fine_slopes.transpose() * tension.asDiagonal() * fine_slopes;
      centrifugal_stiffness_ = 0.5 * (centrifugal_stiffness_ + centrifugal_stiffness_.transpose());
      spin_tension_ = centrifugal_stiffness_;
    }
  }
  // The modes are orthogonal, so ∫ρAΦ_iΦ_k is diagonal (to quadrature accuracy) for a
  // uniform beam, and for a table's Ritz modes (D86); the arrow solve relies on it.
  beam_mass_ = modal_mass_.diagonal();
  const double highest_beta_l = modes_.back().beta() * length;

  // Load grid (docs/model.md (D41)): one Gauss–Legendre rule with 16 + 3⌈β_n L⌉ points.
  const QuadratureRule load_rule =
      gauss_legendre(16 + 3 * static_cast<int>(std::ceil(highest_beta_l)), 0.0, length);
  grid_points_ = load_rule.points;
  grid_weights_ = load_rule.weights;
  grid_shapes_.resize(grid_points_.size(), n);
  for (Eigen::Index g = 0; g < grid_points_.size(); ++g) {
    for (int i = 0; i < n; ++i) grid_shapes_(g, i) = mode_value(i, grid_points_[g]);
  }
  finish_setup();
}

// (D86): the modes of a table's beam, not rotating and clamped, by Rayleigh–Ritz on the first
// P = n + kExtraBasisModes uniform cantilever modes Ψ_a (complete, orthogonal, and the answer
// itself for a uniform beam): M_ab = ∫ m Ψ_a Ψ_b, K_ab = ∫ EI_f Ψ_a'' Ψ_b'', K V = M V Λ.
// The quadrature is composite Gauss–Legendre with the table's stations as panel ends (the
// properties are linear on each panel, the integrands analytic: exact to round-off) and
// panels a sixth of Ψ_P's half-wavelength or finer. Φ_i = Σ_a V_ai Ψ_a, scaled to
// ∫ m Φ_i² = m̄ L (∫Φ² = L for a uniform beam), the sign of Φ_i(L) that of Ψ_i(L); then
// ∫ m Φ_i Φ_k and ∫ EI Φ_i'' Φ_k'' are diagonal to round-off.
void AssumedModesBeam::set_up_nonuniform() {
  const SectionProperties& sections = *parameters_.sections;
  const int n = num_coordinates_;
  const int basis_size = n + kExtraBasisModes;
  const double length = parameters_.length;
  const double radius = parameters_.hub_radius;
  for (int a = 1; a <= basis_size; ++a) basis_.emplace_back(a, length);
  const double beta_l = basis_.back().beta() * length;
  const int panels_per_length = 8 + 2 * static_cast<int>(std::ceil(beta_l));
  std::vector<double> points, weights;
  for (std::size_t s = 0; s + 1 < sections.size(); ++s) {
    const double a = sections.span_fraction[s] * length, b = sections.span_fraction[s + 1] * length;
    const int panels =
        std::max(1, static_cast<int>(std::ceil(panels_per_length * (b - a) / length)));
    const QuadratureRule rule = composite_gauss_legendre(panels, 16, a, b);
    points.insert(points.end(), rule.points.begin(), rule.points.end());
    weights.insert(weights.end(), rule.weights.begin(), rule.weights.end());
  }
  const auto size = static_cast<Eigen::Index>(points.size());
  fine_rule_.points = Eigen::Map<const Eigen::VectorXd>(points.data(), size);
  fine_rule_.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), size);
  Eigen::MatrixXd values(size, basis_size), slopes(size, basis_size), curvatures(size, basis_size);
  Eigen::VectorXd mass(size), stiffness(size);
  for (Eigen::Index q = 0; q < size; ++q) {
    const double x = fine_rule_.points[q];
    for (int a = 0; a < basis_size; ++a) {
      const ModeShapeValue shape = basis_[a].evaluate(x);
      values(q, a) = shape.value;
      slopes(q, a) = shape.slope;
      curvatures(q, a) = shape.curvature;
    }
    mass[q] = fine_rule_.weights[q] * sections.mass_at(x / length);
    stiffness[q] = fine_rule_.weights[q] * sections.flatwise_stiffness_at(x / length);
  }
  const Eigen::MatrixXd basis_mass = values.transpose() * mass.asDiagonal() * values;
  const Eigen::MatrixXd basis_stiffness =
      curvatures.transpose() * stiffness.asDiagonal() * curvatures;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(basis_stiffness,
                                                                         basis_mass);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("assumed modes: the Ritz eigenproblem of the table failed");
  // Eigenvalues ascending, eigenvectors with Vᵀ M V = I: scale to ∫ m Φ² = m_b = m̄ L.
  ritz_ = solver.eigenvectors().leftCols(n) * std::sqrt(parameters_.beam_mass());
  for (int i = 0; i < n; ++i) {
    const double tip = basis_values(length).dot(ritz_.col(i));
    if ((tip < 0.0) != (basis_[i].value(length) < 0.0)) ritz_.col(i) *= -1.0;
  }
  const Eigen::MatrixXd fine_values = values * ritz_, fine_slopes = slopes * ritz_,
                        fine_curvatures = curvatures * ritz_;
  const Eigen::ArrayXd arms = radius + fine_rule_.points.array();
  modal_mass_ = fine_values.transpose() * mass.asDiagonal() * fine_values;
  stiffness_dense_ = fine_curvatures.transpose() * stiffness.asDiagonal() * fine_curvatures;
  mass_coupling_ = fine_values.transpose() * mass;
  moment_coupling_ = fine_values.transpose() * (mass.array() * arms).matrix();
  beam_rotary_inertia_ = (mass.array() * arms.square()).sum();
  integral_weights_ = (fine_values.array().square().colwise() * fine_rule_.weights.array())
                          .colwise()
                          .sum()
                          .transpose();
  if (parameters_.centrifugal_stiffening) {
    Eigen::VectorXd tension(size);  // N is piecewise cubic: exact on the panels (D83)
    for (Eigen::Index q = 0; q < size; ++q)
      tension[q] = fine_rule_.weights[q] * tension_function(fine_rule_.points[q]);
    centrifugal_stiffness_ = fine_slopes.transpose() * tension.asDiagonal() * fine_slopes;
    centrifugal_stiffness_ = 0.5 * (centrifugal_stiffness_ + centrifugal_stiffness_.transpose());
    spin_tension_ = centrifugal_stiffness_;
  }
}

Eigen::VectorXd AssumedModesBeam::basis_values(double x) const {
  Eigen::VectorXd values(static_cast<Eigen::Index>(basis_.size()));
  for (std::size_t a = 0; a < basis_.size(); ++a)
    values[static_cast<Eigen::Index>(a)] = basis_[a].value(x);
  return values;
}

double AssumedModesBeam::mode_value(int i, double x) const {
  if (ritz_.size() == 0) return modes_[i].value(x);
  double value = 0.0;
  for (std::size_t a = 0; a < basis_.size(); ++a)
    value += ritz_(static_cast<Eigen::Index>(a), i) * basis_[a].value(x);
  return value;
}

void AssumedModesBeam::sample_on_grid(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                      Eigen::Ref<Eigen::VectorXd> grid_values) const {
  grid_values.noalias() = grid_shapes_ * coordinates;
}

void AssumedModesBeam::project_from_grid(const Eigen::Ref<const Eigen::VectorXd>& grid_values,
                                         Eigen::Ref<Eigen::VectorXd> coordinates) const {
  coordinates.noalias() = grid_shapes_.transpose() * grid_values;
}

void AssumedModesBeam::apply_stiffness(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                       Eigen::Ref<Eigen::VectorXd> result) const {
  result.noalias() = stiffness_dense_ * coordinates;
}

void AssumedModesBeam::apply_centrifugal_stiffness(
    const Eigen::Ref<const Eigen::VectorXd>& coordinates, Eigen::Ref<Eigen::VectorXd> result,
    Eigen::Ref<Eigen::VectorXd> tension) const {
  result.noalias() = centrifugal_stiffness_ * coordinates;  // K_G = K_J = G (D60)
  tension = result;
}

void AssumedModesBeam::add_centrifugal_terms(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                             const Eigen::Ref<const Eigen::VectorXd>& velocities,
                                             double factor, Eigen::Ref<Eigen::VectorXd> forces,
                                             Eigen::Ref<Eigen::VectorXd> scratch,
                                             double& tension_inertia, double& tension_rate) const {
  scratch.noalias() = centrifugal_stiffness_ * coordinates;  // G c (D60)
  forces.noalias() -= factor * scratch;
  tension_inertia = scratch.dot(coordinates);
  tension_rate = scratch.dot(velocities);
}

double AssumedModesBeam::spin_tension_form(const Eigen::Ref<const Eigen::VectorXd>& a,
                                           const Eigen::Ref<const Eigen::VectorXd>& b) const {
  double sum = 0.0;
  for (int k = 0; k < num_coordinates_; ++k) sum += b[k] * centrifugal_stiffness_.col(k).dot(a);
  return sum;
}

double AssumedModesBeam::modal_sum(const Eigen::Ref<const Eigen::VectorXd>& state, int offset,
                                   double station) const {
  double value = 0.0;
  for (int i = 0; i < num_coordinates_; ++i) {
    value += mode_value(i, station) * state[state_index::kFirstBeam + 2 * i + offset];
  }
  return value;
}

double AssumedModesBeam::deflection(const Eigen::Ref<const Eigen::VectorXd>& state,
                                    double station) const {
  return modal_sum(state, 0, station);
}

double AssumedModesBeam::deflection_rate(const Eigen::Ref<const Eigen::VectorXd>& state,
                                         double station) const {
  return modal_sum(state, 1, station);
}

Eigen::VectorXd AssumedModesBeam::coordinates_from_shape(
    const std::function<double(double)>& shape) const {
  // Least squares in L²(ρA): η = (∫ρAΦΦᵀ)⁻¹ ∫ρA Φ s dx (docs/model.md (D20)).
  Eigen::VectorXd moments = Eigen::VectorXd::Zero(num_coordinates_);
  for (Eigen::Index q = 0; q < fine_rule_.points.size(); ++q) {
    const double x = fine_rule_.points[q];
    const double mass = parameters_.sections ? parameters_.sections->mass_at(x / parameters_.length)
                                             : parameters_.mass_per_length();
    const double weight = fine_rule_.weights[q] * mass * shape(x);
    for (int i = 0; i < num_coordinates_; ++i) moments[i] += weight * mode_value(i, x);
  }
  return modal_mass_.ldlt().solve(moments);
}

Eigen::VectorXd AssumedModesBeam::output_stations() const {
  return Eigen::VectorXd::LinSpaced(num_output_stations_, 0.0, parameters_.length);
}

Eigen::VectorXd AssumedModesBeam::generalized_load(
    const std::function<double(double)>& load) const {
  Eigen::VectorXd result = Eigen::VectorXd::Zero(num_coordinates_);
  for (Eigen::Index q = 0; q < fine_rule_.points.size(); ++q) {
    const double weight = fine_rule_.weights[q] * load(fine_rule_.points[q]);
    for (int i = 0; i < num_coordinates_; ++i)
      result[i] += weight * mode_value(i, fine_rule_.points[q]);
  }
  return result;
}

}  // namespace rotorbeam
