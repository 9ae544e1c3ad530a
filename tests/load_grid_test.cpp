// The finite-difference beam's load grid with tip load points (docs/model.md (D35a)): with
// Prandtl's tip loss the load falls like √(L − x) at the tip, which the nodes' Simpson rule
// integrates at order 1.5 at best; the points uniform in s = √(L − x) with the trapezoidal rule
// in s are second order. Checked on the hover thrust (a steady trim, where only the quadrature
// of the loads differs between grids), against the assumed modes' independent Gauss grid, and
// the state Jacobian on the refined grid against finite differences.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/analysis/hover.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

DiscretizationOptions options(InflowKind inflow, int nodes, int tip_points) {
  DiscretizationOptions o;
  o.method = DiscretizationMethod::finite_difference;
  o.nodes = nodes;
  o.tip_load_points = tip_points;
  o.aerodynamics = AerodynamicsKind::blade_element;
  o.blade_element.inflow = inflow;
  o.polar = std::make_shared<LinearPolar>(5.73, 0.0, 0.01, 0.0, 1.0);
  return o;
}

Parameters paper_beam() {
  Parameters p;
  p.angle_of_attack = 5.0 * kDegree;
  p.centrifugal_stiffening = false;
  return p;
}

// The hover thrust T [N] at 80 rad/s on FD N nodes with M tip load points.
double thrust(InflowKind inflow, int nodes, int tip_points) {
  const auto system = make_discretization(paper_beam(), options(inflow, nodes, tip_points));
  return hover_point(*system, 80.0, 0.0).thrust;
}

// The order of convergence seen in three results on grids refined by 2 each time.
double observed_order(double coarse, double medium, double fine) {
  return testing::observed_order(coarse - medium, medium - fine);
}

TEST(TipLoadPoints, BemtThrustConvergesAtSecondOrderWhereTheNodesDoNot) {
  // Nodes only: halving Δx cuts the error by 2^1.2–2^1.5, not Simpson's 2⁴.
  const double nodes_order =
      observed_order(thrust(InflowKind::bem, 21, 0), thrust(InflowKind::bem, 41, 0),
                     thrust(InflowKind::bem, 81, 0));
  EXPECT_GT(nodes_order, 1.0);
  EXPECT_LT(nodes_order, 1.7);
  // Tip load points on FD N = 21: second order in the spacing of s.
  const double m20 = thrust(InflowKind::bem, 21, 20), m40 = thrust(InflowKind::bem, 21, 40),
               m80 = thrust(InflowKind::bem, 21, 80);
  const double tip_order = observed_order(m20, m40, m80);
  EXPECT_GT(tip_order, 1.8);
  // Against the assumed modes' Gauss grid (an independent quadrature of the same loads: the
  // steady thrust does not depend on the deflection without stiffening): FD N = 21 on its
  // nodes is 3.7 % low, with 40 tip points within 0.1 %.
  DiscretizationOptions gauss = options(InflowKind::bem, 21, 0);
  gauss.method = DiscretizationMethod::assumed_modes;
  gauss.modes = 4;
  const double reference = hover_point(*make_discretization(paper_beam(), gauss), 80.0, 0.0).thrust;
  EXPECT_GT(std::abs(thrust(InflowKind::bem, 21, 0) / reference - 1.0), 0.02);
  EXPECT_NEAR(m40 / reference, 1.0, 1e-3);
  EXPECT_NEAR(m80 / reference, 1.0, 3e-4);
}

TEST(TipLoadPoints, SmoothLoadsKeepTheirIntegral) {
  // Uniform inflow has no tip loss: the nodes' Simpson rule is converged already (to 10⁻⁶),
  // and the refined grid's second-order rule agrees within its error.
  const double nodes = thrust(InflowKind::uniform, 21, 0);
  EXPECT_NEAR(thrust(InflowKind::uniform, 81, 0) / nodes, 1.0, 1e-6);
  EXPECT_NEAR(thrust(InflowKind::uniform, 21, 40) / nodes, 1.0, 5e-4);
  EXPECT_NEAR(thrust(InflowKind::uniform, 21, 160) / nodes, 1.0, 5e-5);
}

// The refined grid goes through sample_on_grid/project_from_grid like the nodes' own: the
// state Jacobian (with the BEMT inflow's implicit derivative) against central differences.
TEST(TipLoadPoints, StateJacobianMatchesFiniteDifferences) {
  Parameters p = paper_beam();
  const auto system = make_discretization(p, options(InflowKind::bem, 11, 12));
  const int n = system->num_states();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  x[state_index::kClimbRate] = 0.4;
  x[state_index::kAngularVelocity] = 85.0;
  const Eigen::VectorXd shape = system->coordinates_from_shape(
      [&](double s) { return -0.02 * uniform_load_shape(s, p.length); });
  for (int k = 0; k < system->num_beam_coordinates(); ++k) {
    x[state_index::beam_coordinate(k)] = shape[k];
    x[state_index::beam_velocity(k)] = 0.3 * shape[k] * (k % 2 == 0 ? 1.0 : -1.0);
  }
  testing::expect_jacobian_matches_differences(*system, x, Eigen::Vector2d(0.0, 2.0));
}

TEST(TipLoadPoints, RefusesBadCountsAndTheAssumedModes) {
  EXPECT_THROW(make_discretization(paper_beam(), options(InflowKind::bem, 21, -1)), InputError);
  EXPECT_THROW(make_discretization(paper_beam(), options(InflowKind::bem, 21, 1001)), InputError);
  DiscretizationOptions modes = options(InflowKind::bem, 21, 10);
  modes.method = DiscretizationMethod::assumed_modes;
  EXPECT_THROW(make_discretization(paper_beam(), modes), InputError);
  // One tip point is the tip node itself: the grid is the nodes, with the trapezoidal weights
  // in s (a valid, if odd, choice).
  EXPECT_NO_THROW(make_discretization(paper_beam(), options(InflowKind::bem, 21, 1)));
}

}  // namespace
}  // namespace rotorbeam
