// Blade-element aerodynamics inside the time simulation (docs/model.md §13, (D65)–(D73)):
// the special case that is the paper's flat plate, the state Jacobian with the inflow's
// implicit derivative against finite differences, the warm start that leaves no trace, the
// quadrature's order, climb, and the hover analysis against momentum theory.

#include "rotorbeam/model/blade_element.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "rotorbeam/analysis/hover.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/momentum_inflow.hpp"
#include "rotorbeam/simulation/simulation.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

DiscretizationOptions blade_element_options(InflowKind inflow, DiscretizationMethod method,
                                            int size) {
  DiscretizationOptions o;
  o.method = method;
  o.nodes = method == DiscretizationMethod::finite_difference ? size : 21;
  o.modes = method == DiscretizationMethod::assumed_modes ? size : 1;
  o.aerodynamics = AerodynamicsKind::blade_element;
  o.blade_element.inflow = inflow;
  o.polar = std::make_shared<LinearPolar>(5.73, 0.0, 0.01, 0.0, 1.0);
  return o;
}

// A state away from the trim: spinning, climbing, the beam bent and moving.
Eigen::VectorXd moving_state(const Dynamics& d, double climb, double spin) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d.num_states());
  x[state_index::kHeight] = 0.3;
  x[state_index::kClimbRate] = climb;
  x[state_index::kAngle] = 1.0;
  x[state_index::kAngularVelocity] = spin;
  const Eigen::VectorXd shape = d.coordinates_from_shape(
      [&](double s) { return -0.02 * uniform_load_shape(s, d.parameters().length); });
  for (int k = 0; k < d.num_beam_coordinates(); ++k) {
    x[state_index::beam_coordinate(k)] = shape[k] * (1.0 + 0.1 * unit(random));
    x[state_index::beam_velocity(k)] = 0.05 * shape[k] * unit(random) * spin;
  }
  return x;
}

// With φ forced to 0, no inflow and the flat-plate polar, (D65)–(D66) are (D15)–(D16): the two
// models agree to round-off through the whole system (derivative, Jacobian, trim).
TEST(BladeElement, ZeroInflowAngleFlatPlateIsThePapersModel) {
  for (const auto method : kDiscretizationMethods) {
    Parameters p = testing::paper_parameters();
    DiscretizationOptions paper = testing::paper_discretization();
    paper.method = method;
    paper.modes = 3;
    DiscretizationOptions element = paper;
    element.aerodynamics = AerodynamicsKind::blade_element;
    element.blade_element.inflow = InflowKind::none;
    element.blade_element.zero_inflow_angle = true;
    element.polar = std::make_shared<FlatPlatePolar>();
    const auto a = make_discretization(p, paper);
    const auto b = make_discretization(p, element);
    const Eigen::VectorXd x = moving_state(*a, 1.5, 90.0);
    Eigen::VectorXd u(2);
    u << 2.0, 1.0;
    Eigen::VectorXd fa(a->num_states()), fb(b->num_states());
    auto wa = a->make_workspace();
    auto wb = b->make_workspace();
    a->derivative(x, u, fa, *wa);
    b->derivative(x, u, fb, *wb);
    EXPECT_LE((fa - fb).norm(), 1e-13 * fa.norm()) << to_string(method);
    Eigen::MatrixXd ja(a->num_states(), a->num_states()), jb = ja;
    a->state_jacobian(x, u, ja, *wa);
    b->state_jacobian(x, u, jb, *wb);
    EXPECT_LE((ja - jb).norm(), 1e-13 * ja.norm()) << to_string(method);
    TrimState ta, tb;
    a->trim(80.0, 0.5, true, ta, *wa);
    b->trim(80.0, 0.5, true, tb, *wb);
    EXPECT_NEAR(ta.force, tb.force, 1e-13 * std::abs(ta.force));
    EXPECT_NEAR(ta.torque, tb.torque, 1e-13 * std::abs(ta.torque));
    EXPECT_LE((ta.beam_coordinates - tb.beam_coordinates).norm(),
              1e-12 * ta.beam_coordinates.norm());
  }
}

// (D71)–(D72): the Jacobian, with the inflow differentiated implicitly, against central
// differences of the derivative (which re-solves the inflow at each perturbed state).
TEST(BladeElement, StateJacobianIncludesTheInflowAndMatchesFiniteDifferences) {
  for (const auto inflow : kInflowKinds) {
    for (const auto method : kDiscretizationMethods) {
      Parameters p = testing::paper_parameters();
      const auto system = make_discretization(
          p, blade_element_options(inflow, method,
                                   method == DiscretizationMethod::finite_difference ? 11 : 2));
      const Eigen::VectorXd x = moving_state(*system, 0.8, 85.0);
      Eigen::VectorXd u(2);
      u << 0.0, 2.0;
      auto w = system->make_workspace();
      const int n = system->num_states();
      Eigen::MatrixXd jacobian(n, n);
      system->state_jacobian(x, u, jacobian, *w);
      Eigen::MatrixXd numeric(n, n);
      Eigen::VectorXd plus(n), minus(n);
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
        Eigen::VectorXd xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        system->derivative(xp, u, plus, *w);
        system->derivative(xm, u, minus, *w);
        numeric.col(j) = (plus - minus) / (2.0 * h);
      }
      // Central differences with h = 1e-6 carry ~1e-7 relative error (h² and round-off / h).
      EXPECT_LE((jacobian - numeric).norm(), 2e-6 * numeric.norm())
          << to_string(inflow) << " " << to_string(method) << "\n"
          << (jacobian - numeric).cwiseAbs().maxCoeff();
      // The inflow's share is not negligible: the climb column without it is different.
      if (inflow != InflowKind::none) {
        const auto frozen = make_discretization(
            p, blade_element_options(InflowKind::none, method,
                                     method == DiscretizationMethod::finite_difference ? 11 : 2));
        Eigen::MatrixXd jf(n, n);
        auto wf = frozen->make_workspace();
        frozen->state_jacobian(x, u, jf, *wf);
        EXPECT_GT(std::abs(jf(state_index::kClimbRate, state_index::kClimbRate) -
                           jacobian(state_index::kClimbRate, state_index::kClimbRate)),
                  0.1 * std::abs(jacobian(state_index::kClimbRate, state_index::kClimbRate)));
      }
    }
  }
}

// The uniform inflow is the unique root of an increasing function (D70): any warm start gives
// the same v_i to the solver's 1e-12 m/s, and it satisfies momentum theory with its thrust.
TEST(BladeElement, UniformInflowIsIndependentOfTheWarmStartAndBalancesMomentum) {
  Parameters p = testing::paper_parameters();
  BladeElementOptions options;
  options.num_blades = 2;
  options.inflow = InflowKind::uniform;
  const BladeElementAerodynamics model(p.air_density, p.chord, 8.0 * kDegree, p.hub_radius,
                                       p.length, std::make_shared<LinearPolar>(5.73, 0.0, 0.01),
                                       options);
  const int size = 41;
  Eigen::VectorXd x(size), w(size), ut(size), up(size);
  for (int g = 0; g < size; ++g) {
    x[g] = p.length * g / (size - 1);
    w[g] = p.length / (size - 1) * ((g == 0 || g == size - 1) ? 0.5 : 1.0);
    ut[g] = (p.hub_radius + x[g]) * 80.0;
    up[g] = 0.7;
  }
  const UniformInflow reference = model.uniform_inflow(x, w, ut, up, 0.7, 0.0);
  EXPECT_GT(reference.induced_velocity, 0.0);
  for (double start : {-50.0, -1.0, 1e-9, 3.0, 1e3, std::nan("")}) {
    const UniformInflow s = model.uniform_inflow(x, w, ut, up, 0.7, start);
    EXPECT_NEAR(s.induced_velocity, reference.induced_velocity, 2e-12) << start;
  }
  const double area = std::numbers::pi * std::pow(p.hub_radius + p.length, 2);
  EXPECT_NEAR(reference.induced_velocity,
              momentum_inflow(reference.thrust, 0.7, p.air_density, area).induced_velocity, 1e-11);
  // At rest the model returns finite loads and no inflow NaN, forward or backward.
  for (double spin : {0.0, -30.0}) {
    const Eigen::VectorXd still = (p.hub_radius + x.array()) * spin;
    const UniformInflow s = model.uniform_inflow(x, w, still, up, 0.7, 0.0);
    EXPECT_TRUE(std::isfinite(s.induced_velocity));
    EXPECT_TRUE(std::isfinite(model.loads(0.5, still[20], 0.7 + s.induced_velocity).normal));
  }
}

// The systems of the warm-start tests: FD N = 21 and AM n = 1 with that inflow.
std::unique_ptr<HubBeamSystem> warm_start_system(InflowKind inflow, DiscretizationMethod method) {
  return make_discretization(
      testing::paper_parameters(),
      blade_element_options(inflow, method,
                            method == DiscretizationMethod::finite_difference ? 21 : 1));
}

// The workspace keeps the inflow solves' last answers as warm starts (docs/model.md (D70),
// (D72)): a workspace that evaluated other states (near, as in a time step, and far) gives the
// derivative and the Jacobian of a fresh one (a cold start from the closed forms) to the
// solvers' tolerance, not bit for bit.
TEST(BladeElement, WarmAndColdStartedEvaluationsAgree) {
  for (const auto inflow : {InflowKind::uniform, InflowKind::bem}) {
    for (const auto method : kDiscretizationMethods) {
      const auto system = warm_start_system(inflow, method);
      const int n = system->num_states();
      const Eigen::VectorXd x = moving_state(*system, 0.8, 85.0);
      Eigen::VectorXd u(2);
      u << 0.0, 2.0;
      Eigen::VectorXd cold(n), warm(n), near(n);
      Eigen::MatrixXd cold_jacobian(n, n), warm_jacobian(n, n);
      system->derivative(x, u, cold, *system->make_workspace());
      system->state_jacobian(x, u, cold_jacobian, *system->make_workspace());
      for (const double scale : {1.0 + 1e-5, 1.3, -2.0}) {
        const auto used = system->make_workspace();
        system->derivative(scale * x, u, near, *used);
        system->derivative(x, u, warm, *used);
        EXPECT_LE((warm - cold).cwiseAbs().maxCoeff(), 1e-12 * cold.cwiseAbs().maxCoeff())
            << to_string(inflow) << " " << to_string(method) << " " << scale;
        system->derivative(scale * x, u, near, *used);
        system->state_jacobian(x, u, warm_jacobian, *used);
        EXPECT_LE((warm_jacobian - cold_jacobian).cwiseAbs().maxCoeff(),
                  1e-12 * cold_jacobian.cwiseAbs().maxCoeff())
            << to_string(inflow) << " " << to_string(method) << " " << scale;
      }
    }
  }
}

// One workspace walked along a trajectory x_k = x_0 + k h ẋ(x_0) (h = 75 µs, as the stages of a
// time step differ: the BEMT's predicted start and one Newton step are accepted) broken by
// jumps that change the stations' inflow angles (climb rate, spin, beam velocities: a state
// scaled as a whole would not, φ is homogeneous of degree 0 in U_t, U_p): at every point the
// derivative and the Jacobian equal those of a fresh workspace (cold starts) to 1e-12 relative,
// whatever the history.
TEST(BladeElement, AWarmWorkspaceAlongAJumpyTrajectoryGivesTheColdAnswers) {
  for (const auto inflow : {InflowKind::uniform, InflowKind::bem}) {
    for (const auto method : kDiscretizationMethods) {
      const auto system = warm_start_system(inflow, method);
      const int n = system->num_states();
      Eigen::VectorXd u(2);
      u << 0.0, 2.0;
      const auto walked = system->make_workspace();
      Eigen::VectorXd x = moving_state(*system, 0.8, 85.0);
      Eigen::VectorXd x_dot(n), cold(n), warm(n);
      Eigen::MatrixXd cold_jacobian(n, n), warm_jacobian(n, n);
      std::mt19937 random(11);
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      for (int leg = 0; leg < 6; ++leg) {
        system->derivative(x, u, x_dot, *system->make_workspace());
        for (int k = 0; k < 12; ++k) {
          const Eigen::VectorXd y = x + (k * 75e-6) * x_dot;
          system->derivative(y, u, cold, *system->make_workspace());
          system->derivative(y, u, warm, *walked);
          EXPECT_LE((warm - cold).cwiseAbs().maxCoeff(), 1e-12 * cold.cwiseAbs().maxCoeff())
              << to_string(inflow) << " " << to_string(method) << " leg " << leg << " " << k;
          if (k % 4 == 1) {
            system->state_jacobian(y, u, cold_jacobian, *system->make_workspace());
            system->state_jacobian(y, u, warm_jacobian, *walked);
            EXPECT_LE((warm_jacobian - cold_jacobian).cwiseAbs().maxCoeff(),
                      1e-12 * cold_jacobian.cwiseAbs().maxCoeff())
                << to_string(inflow) << " " << to_string(method) << " leg " << leg << " " << k;
          }
        }
        // The jump: another climb rate and spin, the beam's velocities shaken.
        x[state_index::kClimbRate] = (leg % 2 == 0 ? -1.5 : 2.5) + 0.3 * leg;
        x[state_index::kAngularVelocity] *= leg % 3 == 0 ? 0.7 : 1.2;
        for (int c = 0; c < system->num_beam_coordinates(); ++c)
          x[state_index::beam_velocity(c)] *= 1.0 + 0.5 * unit(random);
      }
    }
  }
}

// A table polar with the error policy covers ±3°; the rotor, too slow to carry its weight at
// 2° pitch and without torque, sinks, and the sinking tilts the wind until α_e = 2° − φ passes
// 3° at the root. The run stops with a RunError that names the simulated time, the station and
// the angle (issue 13: the angle alone did not say when).
TEST(BladeElement, AnAngleOutsideTheTableStopsTheRunWithTimeStationAndAngle) {
  struct NoInput final : Controller {
    void update(double, const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::VectorXd> input) override {
      input.setZero();
    }
    std::string name() const override { return "none"; }
  } controller;
  struct Discard final : Recorder {
    void record(double, const Eigen::Ref<const Eigen::VectorXd>&,
                const Eigen::Ref<const Eigen::VectorXd>&) override {}
  } recorder;
  Parameters p = testing::paper_parameters();
  p.angle_of_attack = 2.0 * kDegree;
  DiscretizationOptions o =
      blade_element_options(InflowKind::none, DiscretizationMethod::finite_difference, 11);
  o.polar = std::make_shared<TablePolar>(
      std::vector<double>{-3.0 * kDegree, 3.0 * kDegree}, std::vector<double>{-0.3, 0.3},
      std::vector<double>{0.01, 0.01}, OutOfRangePolicy::error, "narrow");
  const auto system = make_discretization(p, o);
  InitialConditions start;
  start.angular_velocity = 80.0;
  SimulationOptions options;
  options.time.end = 1.0;
  std::string message;
  try {
    simulate(*system, controller, initial_state(*system, start), options, recorder);
  } catch (const RunError& error) {
    message = error.what();
  }
  ASSERT_FALSE(message.empty()) << "the run did not stop";
  EXPECT_NE(message.find("at t = "), std::string::npos) << message;
  EXPECT_EQ(message.find("at t = 0 s"), std::string::npos) << message;  // not at the start
  EXPECT_NE(message.find("blade element at x = "), std::string::npos) << message;
  EXPECT_NE(message.find("polar 'narrow': effective angle of attack "), std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;  // one line
  // The time is a time of the run: 0 < t < 1 s.
  const double time = std::stod(message.substr(message.find("at t = ") + 7));
  EXPECT_GT(time, 0.0) << message;
  EXPECT_LT(time, 1.0) << message;
  std::printf("  %s\n", message.c_str());
}

double hover_thrust_coefficient(InflowKind inflow, int nodes, double climb) {
  Parameters p = testing::paper_parameters();
  p.youngs_modulus *= 1e3;  // a stiff beam: the static deflection plays no part in the loads
  p.angle_of_attack = 8.0 * kDegree;
  DiscretizationOptions o =
      blade_element_options(inflow, DiscretizationMethod::finite_difference, nodes);
  o.blade_element.num_blades = 2;
  return hover_point(*make_discretization(p, o), 80.0, climb).thrust_coefficient;
}

// Simpson's rule (D31) on a smooth integrand: the error of C_T falls as Δx⁴ (uniform inflow;
// BEMT with tip loss has the √(R − r) of F at the tip, which lowers the order there).
TEST(BladeElement, ThrustCoefficientConvergesAtTheQuadraturesOrder) {
  // Differences of successive refinements (no reference value needed): Δ_k = C_T(2N) − C_T(N).
  double ct[4];
  const int nodes[4] = {41, 81, 161, 321};  // 21 nodes are not yet asymptotic (order 3.7)
  for (int i = 0; i < 4; ++i) ct[i] = hover_thrust_coefficient(InflowKind::uniform, nodes[i], 0.0);
  const double order_1 = std::log2(std::abs((ct[1] - ct[0]) / (ct[2] - ct[1])));
  const double order_2 = std::log2(std::abs((ct[2] - ct[1]) / (ct[3] - ct[2])));
  EXPECT_NEAR(order_1, 4.0, 0.2) << ct[0] << " " << ct[1] << " " << ct[2] << " " << ct[3];
  EXPECT_NEAR(order_2, 4.0, 0.1) << ct[0] << " " << ct[1] << " " << ct[2] << " " << ct[3];
}

// Climb tilts the wind and lowers α_e: C_T falls monotonically with V_c, for every inflow.
TEST(BladeElement, ThrustFallsMonotonicallyWithClimbSpeed) {
  for (const auto inflow : kInflowKinds) {
    double previous = hover_thrust_coefficient(inflow, 21, 0.0);
    for (double climb : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0}) {
      const double now = hover_thrust_coefficient(inflow, 21, climb);
      EXPECT_LT(now, previous) << to_string(inflow) << " at " << climb << " m/s";
      previous = now;
    }
  }
}

// The hover analysis against momentum theory: the power is at least the ideal one (FM < 1),
// the uniform inflow is momentum theory's for the thrust, and the steady climb rate found
// makes the thrust equal the weight.
TEST(BladeElement, HoverPointObeysMomentumTheoryAndTheSteadyClimbCarriesTheWeight) {
  Parameters p = testing::paper_parameters();
  p.angle_of_attack = 5.0 * kDegree;
  const auto system = make_discretization(
      p, blade_element_options(InflowKind::uniform, DiscretizationMethod::finite_difference, 21));
  const HoverPoint point = hover_point(*system, 100.0, 0.0);
  const double area = std::numbers::pi * std::pow(p.hub_radius + p.length, 2);
  EXPECT_NEAR(point.uniform_inflow, std::sqrt(point.thrust / (2.0 * p.air_density * area)), 1e-9);
  EXPECT_GT(point.figure_of_merit, 0.3);
  EXPECT_LT(point.figure_of_merit, 1.0);
  EXPECT_NEAR(point.power, point.torque * 100.0, 1e-12 * point.power);
  const double climb = steady_climb_rate(*system, 100.0);
  EXPECT_GT(climb, 0.0);  // 100 rad/s is above this rotor's hover speed at 5°
  const HoverPoint at_climb = hover_point(*system, 100.0, climb);
  EXPECT_NEAR(at_climb.thrust, p.total_mass() * p.gravity, 1e-8 * at_climb.thrust);
}

BladeElementAerodynamics make_element(double air_density, int blades, double twist,
                                      InflowKind inflow) {
  BladeElementOptions options;
  options.num_blades = blades;
  options.twist = twist;
  options.inflow = inflow;
  return BladeElementAerodynamics(air_density, 0.025, 0.1, 0.1, 1.0,
                                  std::make_shared<FlatPlatePolar>(), options);
}

TEST(BladeElement, RefusesBadInput) {
  EXPECT_THROW(make_element(1.2, 0, 0.0, InflowKind::none), InputError);
  EXPECT_THROW(make_element(1.2, 1, 89.0 * kDegree, InflowKind::none), InputError);
  EXPECT_THROW(make_element(0.0, 1, 0.0, InflowKind::uniform), InputError);
  EXPECT_THROW(make_element(0.0, 1, 0.0, InflowKind::bem), InputError);
  EXPECT_NO_THROW(make_element(0.0, 1, 0.0, InflowKind::none));
}

}  // namespace
}  // namespace rotorbeam
