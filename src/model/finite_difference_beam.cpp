#include "rotorbeam/model/finite_difference_beam.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/quadrature.hpp"

namespace rotorbeam {

FiniteDifferenceBeam::FiniteDifferenceBeam(const Parameters& parameters,
                                           std::shared_ptr<const AerodynamicModel> aerodynamics,
                                           int num_nodes, int tip_load_points)
    : HubBeamSystem(parameters, std::move(aerodynamics)),
      num_nodes_(num_nodes),
      tip_load_points_(tip_load_points) {
  if (num_nodes < kMinNodes) {
    throw InputError("discretization.nodes = " + std::to_string(num_nodes) +
                     ": the finite-difference beam needs at least " + std::to_string(kMinNodes) +
                     " nodes");
  }
  if (num_nodes > kMaxNodes) {
    throw InputError("discretization.nodes = " + std::to_string(num_nodes) +
                     ": the finite-difference beam takes at most " + std::to_string(kMaxNodes) +
                     " nodes (its stable step falls as 1/N^2)");
  }
  if (tip_load_points < 0 || tip_load_points > kMaxTipLoadPoints) {
    throw InputError("discretization.tip_load_points = " + std::to_string(tip_load_points) +
                     ": must be between 0 and " + std::to_string(kMaxTipLoadPoints));
  }
  const double length = parameters_.length;
  const double rho_a = parameters_.mass_per_length();
  const double ei = parameters_.bending_stiffness();
  const double radius = parameters_.hub_radius;
  const int n = num_nodes - 1;
  num_coordinates_ = n;
  node_spacing_ = length / (num_nodes - 1);
  weights_ = simpson_weights(num_nodes);

  node_points_ = Eigen::VectorXd::LinSpaced(num_nodes, 0.0, length);
  node_weights_ = weights_ * node_spacing_;
  set_up_load_grid(tip_load_points);
  if (parameters_.sections) {
    set_up_nonuniform(radius);
  } else {
    beam_rotary_inertia_ =
        rho_a * (node_weights_.array() * (radius + node_points_.array()).square()).sum();

    // Node j = k + 2 carries coordinate k; m_j = ρA w_j Δx (docs/model.md (D35)).
    beam_mass_ = rho_a * node_weights_.tail(n);
    mass_coupling_ = beam_mass_;
    moment_coupling_ = beam_mass_.cwiseProduct((radius + node_points_.tail(n).array()).matrix());

    // EI w_j Δx D⁴ with the ghost-node rows of docs/model.md (D34).
    const double scale = ei / std::pow(node_spacing_, 4);
    stiffness_band_.assign(n, {1.0, -4.0, 6.0, -4.0, 1.0});
    stiffness_band_[0] = {0.0, 0.0, 7.0, -4.0, 1.0};       // j = 2 (v_0 = v_2, v_1 = 0)
    stiffness_band_[1][0] = 0.0;                           // j = 3: v_1 = 0
    stiffness_band_[n - 2] = {1.0, -4.0, 5.0, -2.0, 0.0};  // j = N−1
    stiffness_band_[n - 1] = {2.0, -4.0, 2.0, 0.0, 0.0};   // j = N
    for (int k = 0; k < n; ++k) {
      for (auto& coefficient : stiffness_band_[k]) coefficient *= scale * node_weights_[k + 1];
    }
  }
  stiffness_dense_ = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    for (int d = 0; d < 5; ++d) {
      const int column = k - 2 + d;
      if (column >= 0 && column < n) stiffness_dense_(k, column) = stiffness_band_[k][d];
    }
  }
  if (parameters_.centrifugal_stiffening) {
    // N at the cell midpoints x = (i + ½) Δx, i = 0..n; i = n is the ghost half-cell past the
    // tip that the collocation at node N uses (D61).
    half_cell_tension_.resize(n + 1);
    for (int i = 0; i <= n; ++i)
      half_cell_tension_[i] = tension_function((i + 0.5) * node_spacing_);
    centrifugal_row_scale_ = node_weights_.tail(n) / (node_spacing_ * node_spacing_);
    centrifugal_stiffness_.resize(n, n);
    spin_tension_.resize(n, n);
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k) {
      unit[k] = 1.0;
      apply_centrifugal_stiffness(unit, centrifugal_stiffness_.col(k), spin_tension_.col(k));
      unit[k] = 0.0;
    }
  }
  finish_setup();
}

// (D84)–(D85): a table of properties. The masses m_j = m(x_j) w_j Δx, and the bending term in
// the conservative (moment) form (EI v'')'' ≈ δ²(M)_j / Δx², M_i = EI(x_i) δ²(v)_i / Δx², with
// the moment at the nodes (where δ² is centred), the clamped root's ghost v_0 = v_2, a
// moment-free tip M_N = 0 and a shear-free tip M_{N+1} = M_{N−1}. For a constant EI these are
// the rows of (D34) exactly.
void FiniteDifferenceBeam::set_up_nonuniform(double radius) {
  const SectionProperties& sections = *parameters_.sections;
  const int n = num_coordinates_;
  const double length = parameters_.length;
  Eigen::VectorXd node_mass(num_nodes_), node_stiffness(num_nodes_);
  for (int i = 0; i < num_nodes_; ++i) {
    const double xi = node_points_[i] / length;
    node_mass[i] = sections.mass_at(xi);
    node_stiffness[i] = sections.flatwise_stiffness_at(xi);
  }
  const Eigen::ArrayXd arms = radius + node_points_.array();
  beam_rotary_inertia_ = (node_mass.array() * node_weights_.array() * arms.square()).sum();
  beam_mass_ = node_mass.tail(n).cwiseProduct(node_weights_.tail(n));
  mass_coupling_ = beam_mass_;
  moment_coupling_ = beam_mass_.cwiseProduct(arms.tail(n).matrix());
  integral_weights_ = node_weights_.tail(n);

  // Moment M_i (node i = 0 … N−1, 0-based) in terms of the coordinates c_{i−1} = v_i, times Δx⁴
  // over the row's weight: coefficients of c_{i−2}, c_{i−1}, c_i (v_{i−1}, v_i, v_{i+1}).
  const auto moment = [&](int i, std::array<double, 3>& coefficients) {
    const double e = node_stiffness[i];
    coefficients = {e, -2.0 * e, e};
    if (i == 0) coefficients = {0.0, 0.0, 2.0 * e};           // v_{−1} = v_1 (clamped), v_0 = 0
    if (i == 1) coefficients[0] = 0.0;                        // v_0 = 0
    if (i >= num_nodes_ - 1) coefficients = {0.0, 0.0, 0.0};  // M at the free tip
  };
  const double scale = 1.0 / std::pow(node_spacing_, 4);
  stiffness_band_.assign(n, {0.0, 0.0, 0.0, 0.0, 0.0});
  std::array<double, 3> m{};
  for (int k = 0; k < n; ++k) {
    const int i = k + 1;  // the row's node
    auto& row = stiffness_band_[k];
    // δ²(M)_i = M_{i+1} − 2 M_i + M_{i−1}; at the tip M_{i+1} = M_{i−1}.
    const bool tip = i == num_nodes_ - 1;
    const std::array<std::pair<int, double>, 3> terms = {
        std::pair{i - 1, tip ? 2.0 : 1.0}, std::pair{i, -2.0}, std::pair{i + 1, tip ? 0.0 : 1.0}};
    for (const auto& [node, factor] : terms) {
      if (factor == 0.0) continue;
      moment(node, m);
      // M_node touches v_{node−1..node+1} = c_{node−2..node}: band offsets node − 2 − (k − 2).
      for (int e = 0; e < 3; ++e) {
        const int column = node - 2 + e;
        if (column < 0 || column >= n) continue;
        row[column - k + 2] += factor * m[e];
      }
    }
    for (auto& coefficient : row) coefficient *= scale * node_weights_[k + 1];
  }
}

// (D35a): the nodes, and with M tip points also x = L − s² for s = i√L/M, i = 1..M − 1
// (uniform in s = √(L − x), clustered at the tip), merged in order of x. The weights integrate
// ∫p dx = ∫ p 2s ds by the trapezoidal rule in s, which is second order in the spacing of s
// even where the load falls like √(L − x) (Prandtl's tip loss, docs/model.md (D68)) and the
// nodes' Simpson rule is only of order 1.5; on the last panel, next to the tip, the trapezoidal
// rule in x, so that the tip node keeps a weight (its load enters its collocated equation).
void FiniteDifferenceBeam::set_up_load_grid(int tip_points) {
  const double length = parameters_.length;
  if (tip_points == 0) {
    grid_points_ = node_points_;
    grid_weights_ = node_weights_;
    return;
  }
  std::vector<double> points(node_points_.data(), node_points_.data() + num_nodes_);
  const double root = std::sqrt(length);
  for (int i = 1; i < tip_points; ++i) {
    const double s = root * i / tip_points;
    points.push_back(length - s * s);
  }
  std::sort(points.begin(), points.end());
  // A tip point within 10⁻⁹ Δx of a node is that node.
  const double merge = 1e-9 * node_spacing_;
  points.erase(
      std::unique(points.begin(), points.end(), [&](double a, double b) { return b - a < merge; }),
      points.end());
  const auto size = static_cast<Eigen::Index>(points.size());
  grid_points_ = Eigen::Map<const Eigen::VectorXd>(points.data(), size);
  grid_weights_ = Eigen::VectorXd::Zero(size);
  for (Eigen::Index g = 0; g + 1 < size; ++g) {
    const double a = grid_points_[g], b = grid_points_[g + 1];
    if (g + 2 == size) {  // the tip panel: trapezoidal in x
      grid_weights_[g] += 0.5 * (b - a);
      grid_weights_[g + 1] += 0.5 * (b - a);
      continue;
    }
    const double sa = std::sqrt(length - a), sb = std::sqrt(length - b);  // sa > sb
    grid_weights_[g] += (sa - sb) * sa;                                   // ½ (sa − sb) · 2 sa
    grid_weights_[g + 1] += (sa - sb) * sb;
  }
  // Where each grid point lies between the nodes, and which grid point each node is.
  grid_left_node_.resize(size);
  grid_fraction_.resize(size);
  node_grid_index_.resize(num_coordinates_);
  for (Eigen::Index g = 0; g < size; ++g) {
    const double position = grid_points_[g] / node_spacing_;
    const int nearest = static_cast<int>(std::lround(position));
    if (std::abs(position - nearest) < 1e-9) {                 // node `nearest` (0-based) itself
      grid_left_node_[g] = std::min(nearest, num_nodes_ - 2);  // the tip node: 1 of the way
      grid_fraction_[g] = nearest - grid_left_node_[g];
      if (nearest >= 1) node_grid_index_[nearest - 1] = static_cast<int>(g);
    } else {
      grid_left_node_[g] = static_cast<int>(std::floor(position));
      grid_fraction_[g] = position - grid_left_node_[g];
    }
  }
  node_load_scale_.resize(num_coordinates_);
  for (int k = 0; k < num_coordinates_; ++k)
    node_load_scale_[k] = node_weights_[k + 1] / grid_weights_[node_grid_index_[k]];
}

// (D35a): linear interpolation between the nodes (v_1 = 0), O(Δx²) like the stencil.
void FiniteDifferenceBeam::sample_on_grid(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                          Eigen::Ref<Eigen::VectorXd> grid_values) const {
  if (tip_load_points_ == 0) {
    grid_values[0] = 0.0;
    grid_values.tail(num_coordinates_) = coordinates;
    return;
  }
  // Node j (0-based) holds coordinates[j − 1]; node 0 is clamped.
  const auto nodal = [&](int node) { return node == 0 ? 0.0 : coordinates[node - 1]; };
  for (Eigen::Index g = 0; g < grid_points_.size(); ++g) {
    const int left = grid_left_node_[g];
    const double f = grid_fraction_[g];
    grid_values[g] = (1.0 - f) * nodal(left) + f * nodal(left + 1);
  }
}

// (D35a): the equations stay collocated at the nodes, weighted by w_j Δx, whatever the grid:
// the load at node j's grid point, its grid weight W_g exchanged for w_j Δx.
void FiniteDifferenceBeam::project_from_grid(const Eigen::Ref<const Eigen::VectorXd>& grid_values,
                                             Eigen::Ref<Eigen::VectorXd> coordinates) const {
  if (tip_load_points_ == 0) {
    coordinates = grid_values.tail(num_coordinates_);
    return;
  }
  for (int k = 0; k < num_coordinates_; ++k)
    coordinates[k] = node_load_scale_[k] * grid_values[node_grid_index_[k]];
}

void FiniteDifferenceBeam::apply_stiffness(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                           Eigen::Ref<Eigen::VectorXd> result) const {
  const int n = num_coordinates_;
  for (int k = 0; k < n; ++k) {
    const auto& row = stiffness_band_[k];
    double sum = 0.0;
    for (int d = std::max(0, 2 - k); d < 5 && k - 2 + d < n; ++d)
      sum += row[d] * coordinates[k - 2 + d];
    result[k] = sum;
  }
}

// (D61): node j = k + 2 carries c_k; cell i lies between nodes i + 1 and i + 2, with the
// difference d_i = v_{i+2} − v_{i+1} (v_1 = 0) and the flux N_{i+½} d_i. Then
//   (K_J c)_k = (flux_k − flux_{k+1}) / Δx        (the gradient of ½ Σ_i N_{i+½} d_i² / Δx, the
//                                                   midpoint rule of ∫N v'² with v' = d/Δx),
//   (K_G c)_k = w_j Δx (flux_k − flux_{k+1}) / Δx² (−(N v')' collocated, weighted like K),
// where at the tip K_J has no cell past node N and K_G the ghost v_{N+1} = 2 v_N − v_{N−1}, so
// d_N = d_{N−1} at N(L + Δx/2). Two flops per band entry, O(N), no allocation.
void FiniteDifferenceBeam::apply_centrifugal_stiffness(
    const Eigen::Ref<const Eigen::VectorXd>& coordinates, Eigen::Ref<Eigen::VectorXd> result,
    Eigen::Ref<Eigen::VectorXd> tension) const {
  const int n = num_coordinates_;
  const double inverse_spacing = 1.0 / node_spacing_;
  double flux = half_cell_tension_[0] * coordinates[0];
  for (int k = 0; k < n; ++k) {
    const double difference =
        k + 1 < n ? coordinates[k + 1] - coordinates[k] : coordinates[k] - coordinates[k - 1];
    const double next_flux = half_cell_tension_[k + 1] * difference;
    const double inner = k + 1 < n ? next_flux : 0.0;
    tension[k] = (flux - inner) * inverse_spacing;
    result[k] = node_weights_[k + 1] * inverse_spacing * inverse_spacing * (flux - next_flux);
    flux = next_flux;
  }
}

// The same fluxes as apply_centrifugal_stiffness, in one pass that also sums the cell forms
// Σ N_{i+½} d_i(c) d_i(c) / Δx and Σ N_{i+½} d_i(c) d_i(ċ) / Δx of (D61a).
void FiniteDifferenceBeam::add_centrifugal_terms(
    const Eigen::Ref<const Eigen::VectorXd>& coordinates,
    const Eigen::Ref<const Eigen::VectorXd>& velocities, double factor,
    Eigen::Ref<Eigen::VectorXd> forces, Eigen::Ref<Eigen::VectorXd> /*scratch*/,
    double& tension_inertia, double& tension_rate) const {
  const int n = num_coordinates_;
  const double* tension = half_cell_tension_.data();
  const double* scale = centrifugal_row_scale_.data();
  double flux = tension[0] * coordinates[0];
  double inertia = flux * coordinates[0];
  double rate = flux * velocities[0];
  for (int k = 0; k + 1 < n; ++k) {
    const double difference = coordinates[k + 1] - coordinates[k];
    const double next_flux = tension[k + 1] * difference;
    forces[k] -= factor * scale[k] * (flux - next_flux);
    inertia += next_flux * difference;
    rate += next_flux * (velocities[k + 1] - velocities[k]);
    flux = next_flux;
  }
  // Node N: the ghost cell past the tip has the last cell's difference (D61).
  const double ghost_flux = tension[n] * (coordinates[n - 1] - coordinates[n - 2]);
  forces[n - 1] -= factor * scale[n - 1] * (flux - ghost_flux);
  tension_inertia = inertia / node_spacing_;
  tension_rate = rate / node_spacing_;
}

double FiniteDifferenceBeam::spin_tension_form(const Eigen::Ref<const Eigen::VectorXd>& a,
                                               const Eigen::Ref<const Eigen::VectorXd>& b) const {
  // Σ_i N_{i+½} d_i(a) d_i(b) / Δx over the N − 1 cells of the beam (D61).
  double sum = half_cell_tension_[0] * a[0] * b[0];
  for (int i = 1; i < num_coordinates_; ++i)
    sum += half_cell_tension_[i] * (a[i] - a[i - 1]) * (b[i] - b[i - 1]);
  return sum / node_spacing_;
}

double FiniteDifferenceBeam::interpolate(const Eigen::Ref<const Eigen::VectorXd>& state, int offset,
                                         double station) const {
  // Four-point Lagrange interpolation on the nodes around `station` (node 1 holds 0).
  const auto nodal = [&](int node) {  // node index 0..N−1
    return node == 0 ? 0.0 : state[state_index::kFirstBeam + 2 * (node - 1) + offset];
  };
  const double position = std::clamp(station / node_spacing_, 0.0, double(num_nodes_ - 1));
  const int first = std::clamp(static_cast<int>(std::floor(position)) - 1, 0, num_nodes_ - 4);
  double value = 0.0;
  for (int i = 0; i < 4; ++i) {
    double basis = 1.0;
    for (int j = 0; j < 4; ++j) {
      if (j != i) basis *= (position - (first + j)) / double(i - j);
    }
    value += basis * nodal(first + i);
  }
  return value;
}

double FiniteDifferenceBeam::deflection(const Eigen::Ref<const Eigen::VectorXd>& state,
                                        double station) const {
  return interpolate(state, 0, station);
}

double FiniteDifferenceBeam::deflection_rate(const Eigen::Ref<const Eigen::VectorXd>& state,
                                             double station) const {
  return interpolate(state, 1, station);
}

Eigen::VectorXd FiniteDifferenceBeam::coordinates_from_shape(
    const std::function<double(double)>& shape) const {
  Eigen::VectorXd coordinates(num_coordinates_);
  for (int k = 0; k < num_coordinates_; ++k) coordinates[k] = shape(node_points_[k + 1]);
  return coordinates;
}

Eigen::VectorXd FiniteDifferenceBeam::generalized_load(
    const std::function<double(double)>& load) const {
  Eigen::VectorXd result(num_coordinates_);
  for (int k = 0; k < num_coordinates_; ++k) {
    result[k] = node_weights_[k + 1] * load(node_points_[k + 1]);
  }
  return result;
}

}  // namespace rotorbeam
