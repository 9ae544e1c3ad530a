#pragma once
// Assumed-modes beam (docs/model.md (D36)–(D41)): v(x, t) = Σ_i Φ_i(x) η_i(t) with the clamped-free
// eigenfunctions of mode_shapes.hpp (with a table of properties, the Ritz modes of (D86)). Constant
// Galerkin integrals (∫ρAΦ_iΦ_k, ∫ρAΦ_i, ∫ρA(r+x)Φ_i, ∫EIΦ_i''Φ_k'') are computed once by fine
// composite Gauss–Legendre; the aerodynamic integrals by Gauss–Legendre with 16 + 3⌈β_n L⌉ points,
// which resolves the highest mode.

#include <vector>

#include "rotorbeam/model/hub_beam_system.hpp"
#include "rotorbeam/model/mode_shapes.hpp"
#include "rotorbeam/model/quadrature.hpp"

namespace rotorbeam {

class AssumedModesBeam final : public HubBeamSystem {
 public:
  static constexpr int kMaxModes = 40;
  /// With a table of properties, the Ritz basis has this many cantilever modes more than n.
  static constexpr int kExtraBasisModes = 12;

  /// 1 ≤ num_modes ≤ kMaxModes (InputError otherwise); output is reconstructed at
  /// num_output_stations equally spaced stations.
  AssumedModesBeam(const Parameters& parameters,
                   std::shared_ptr<const AerodynamicModel> aerodynamics, int num_modes,
                   int num_output_stations = 21);

  DiscretizationMethod method() const override { return DiscretizationMethod::assumed_modes; }
  int num_modes() const { return num_coordinates_; }
  /// The uniform beam's modes (with a table of properties: the first n of its Ritz basis).
  const std::vector<CantileverMode>& modes() const { return modes_; }
  /// Φ_i(x) [-], the i-th mode (0-based) in use: the uniform beam's, or a table's Ritz mode (D86).
  double mode_value(int i, double x) const;
  /// ∫ρA Φ_i Φ_k dx, the full Galerkin mass matrix of the beam (diagonal for a uniform beam).
  const Eigen::MatrixXd& modal_mass_matrix() const { return modal_mass_; }

  double deflection(const Eigen::Ref<const Eigen::VectorXd>& state, double station) const override;
  double deflection_rate(const Eigen::Ref<const Eigen::VectorXd>& state,
                         double station) const override;
  Eigen::VectorXd coordinates_from_shape(const std::function<double(double)>& shape) const override;
  Eigen::VectorXd output_stations() const override;
  Eigen::VectorXd generalized_load(const std::function<double(double)>& load) const override;

 protected:
  void sample_on_grid(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                      Eigen::Ref<Eigen::VectorXd> grid_values) const override;
  void project_from_grid(const Eigen::Ref<const Eigen::VectorXd>& grid_values,
                         Eigen::Ref<Eigen::VectorXd> coordinates) const override;
  void apply_stiffness(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                       Eigen::Ref<Eigen::VectorXd> result) const override;
  void apply_centrifugal_stiffness(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                                   Eigen::Ref<Eigen::VectorXd> result,
                                   Eigen::Ref<Eigen::VectorXd> tension) const override;
  void add_centrifugal_terms(const Eigen::Ref<const Eigen::VectorXd>& coordinates,
                             const Eigen::Ref<const Eigen::VectorXd>& velocities, double factor,
                             Eigen::Ref<Eigen::VectorXd> forces,
                             Eigen::Ref<Eigen::VectorXd> scratch, double& tension_inertia,
                             double& tension_rate) const override;
  double spin_tension_form(const Eigen::Ref<const Eigen::VectorXd>& a,
                           const Eigen::Ref<const Eigen::VectorXd>& b) const override;

 private:
  double modal_sum(const Eigen::Ref<const Eigen::VectorXd>& state, int offset,
                   double station) const;

  /// The Ritz modes of a table of properties (D86).
  void set_up_nonuniform();
  Eigen::VectorXd basis_values(double x) const;  ///< Ψ_a(x), a = 1 … P

  std::vector<CantileverMode> modes_;
  std::vector<CantileverMode> basis_;  ///< Ψ_a, the Ritz basis (a table of properties only)
  Eigen::MatrixXd ritz_;               ///< V, P × n: Φ_i = Σ_a V_ai Ψ_a; empty when uniform
  int num_output_stations_;
  QuadratureRule fine_rule_;     ///< for the constant integrals
  Eigen::MatrixXd grid_shapes_;  ///< S_gi = Φ_i(x_g) on the load grid
  Eigen::MatrixXd modal_mass_;   ///< ∫ρA Φ_i Φ_k dx
};

}  // namespace rotorbeam
