#pragma once
// Finite-difference beam (docs/model.md (D30)–(D35)): N equally spaced nodes x_j = (j−1)Δx, v_1 = 0
// fixed, unknowns v_2..v_N. Integrals by the Simpson (+3/8) weights w_j; the fourth
// derivative by the centred 5-point operator with ghost nodes from the boundary conditions,
// so its rows near the ends are
//   j = 2:    7v_2 − 4v_3 + v_4
//   j = N−1:  v_{N−3} − 4v_{N−2} + 5v_{N−1} − 2v_N
//   j = N:    2v_{N−2} − 4v_{N−1} + 2v_N          (all over Δx⁴), error O(Δx²).
// Equation (D11) is collocated at nodes 2..N and weighted by m_j = ρA w_j Δx. With a table of
// properties (Parameters::sections) m_j = m(x_j) w_j Δx and the bending term is the conservative
// δ²(EI δ²v) of (D84)–(D85), which is the stencil above for a constant EI.

#include <array>
#include <vector>

#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

class FiniteDifferenceBeam final : public HubBeamSystem {
 public:
  static constexpr int kMinNodes = 5;
  /// Past it the input is surely a typo: the stable step falls as 1/N², the cost of a step
  /// grows as N.
  static constexpr int kMaxNodes = 1001;
  static constexpr int kMaxTipLoadPoints = 1000;

  /// kMinNodes ≤ num_nodes ≤ kMaxNodes, 0 ≤ tip_load_points ≤ kMaxTipLoadPoints (InputError
  /// otherwise). The air loads act on the nodes (tip_load_points = 0, the paper's) or on the
  /// nodes and tip_load_points − 1 more points clustered at the tip (D35a).
  FiniteDifferenceBeam(const Parameters& parameters,
                       std::shared_ptr<const AerodynamicModel> aerodynamics, int num_nodes,
                       int tip_load_points = 0);

  DiscretizationMethod method() const override { return DiscretizationMethod::finite_difference; }
  int num_nodes() const { return num_nodes_; }
  int tip_load_points() const { return tip_load_points_; }
  double node_spacing() const { return node_spacing_; }                   ///< Δx [m]
  const Eigen::VectorXd& quadrature_weights() const { return weights_; }  ///< w_j [-]

  double deflection(const Eigen::Ref<const Eigen::VectorXd>& state, double station) const override;
  double deflection_rate(const Eigen::Ref<const Eigen::VectorXd>& state,
                         double station) const override;
  Eigen::VectorXd coordinates_from_shape(const std::function<double(double)>& shape) const override;
  Eigen::VectorXd output_stations() const override { return node_points_; }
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
  /// Value at `station` of the piecewise cubic through the nodal values (v_1 = 0).
  double interpolate(const Eigen::Ref<const Eigen::VectorXd>& state, int offset,
                     double station) const;

  void set_up_load_grid(int tip_points);
  /// The masses, couplings and bending band of a table of properties (D84)–(D85).
  void set_up_nonuniform(double radius);

  int num_nodes_;
  int tip_load_points_;
  double node_spacing_;
  Eigen::VectorXd weights_;
  Eigen::VectorXd node_points_;   ///< x_j [m], j = 1..N
  Eigen::VectorXd node_weights_;  ///< w_j Δx [m]
  // With tip load points (D35a): grid point g lies at grid_fraction_[g] of the way from node
  // grid_left_node_[g] (0-based) to the next; node j = k + 2 is grid point node_grid_index_[k],
  // whose load is scaled by node_load_scale_[k] = w_j Δx / W_g.
  std::vector<int> grid_left_node_;
  std::vector<double> grid_fraction_;
  std::vector<int> node_grid_index_;
  Eigen::VectorXd node_load_scale_;
  /// Row k (node j = k+2) of EI w_j Δx D⁴: coefficients of c_{k−2}..c_{k+2}.
  std::vector<std::array<double, 5>> stiffness_band_;
  /// N((i + ½) Δx) [kg·m], i = 0..N−1, the last past the tip (D61); empty when unstiffened.
  Eigen::VectorXd half_cell_tension_;
  /// w_j Δx / Δx² [1/m] of the K_G row of node j = k + 2 (D61); empty when unstiffened.
  Eigen::VectorXd centrifugal_row_scale_;
};

}  // namespace rotorbeam
