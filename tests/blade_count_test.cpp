// docs/model.md (D74): N_b identical blades that deflect alike put N_b times one blade's mass,
// inertia, coupling, Coriolis and tension terms and loads into the hub equations; the beam
// equations stay one blade's. Checked against the invariants written out by hand with their
// N_b factors (and shown to fail with N_b = 1's), an exact scaling identity, the rigid rotor's
// closed form, the hover speed's closed form and the hub-held facts that do not depend on N_b.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "rotorbeam/analysis/hover.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/model/blade_element.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "rotorbeam/study/run.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// N_b blade elements with the flat-plate polar (C_L = 2π α_e); no inflow, so that each blade's
// loads depend on its own section speeds only, whatever N_b.
std::shared_ptr<const AerodynamicModel> blade_elements(const Parameters& p, int blades,
                                                       InflowKind inflow = InflowKind::none) {
  BladeElementOptions options;
  options.num_blades = blades;
  options.inflow = inflow;
  return std::make_shared<BladeElementAerodynamics>(p.air_density, p.chord, p.angle_of_attack,
                                                    p.hub_radius, p.length, nullptr, options);
}

// One blade's constants from the public interface (D22): m_c = ∫ρA φ dx, s_c = ∫ρA (r+x) φ dx,
// J_0 = ∫ρA (r+x)² dx in closed form, M_cc, K, K_J; and the N_b-blade invariants (D74) built
// from them by hand, for any N_b the caller names (not the model's).
struct HandInvariants {
  Parameters p;
  Eigen::VectorXd mass_coupling, moment_coupling, beam_mass;
  Eigen::MatrixXd stiffness, tension;
  double rotary_inertia = 0.0;

  explicit HandInvariants(const HubBeamSystem& system)
      : p(system.parameters()),
        beam_mass(system.beam_mass_diagonal()),
        stiffness(system.stiffness_matrix()),
        tension(system.spin_tension_matrix()) {
    const double rho_a = p.mass_per_length();
    const double r = p.hub_radius;
    mass_coupling = system.generalized_load([&](double) { return rho_a; });
    moment_coupling = system.generalized_load([&](double x) { return rho_a * (r + x); });
    rotary_inertia = rho_a * (std::pow(r + p.length, 3) - std::pow(r, 3)) / 3.0;
  }
  static Eigen::VectorXd coordinates(const Eigen::VectorXd& x, int n) {
    Eigen::VectorXd c(n);
    for (int k = 0; k < n; ++k) c[k] = x[state_index::beam_coordinate(k)];
    return c;
  }
  static Eigen::VectorXd velocities(const Eigen::VectorXd& x, int n) {
    Eigen::VectorXd c(n);
    for (int k = 0; k < n; ++k) c[k] = x[state_index::beam_velocity(k)];
    return c;
  }
  double total_mass(double blades) const { return p.hub_mass + blades * p.beam_mass(); }
  // I_H + N_b J_b(c), J_b = J_0 + sin²α cᵀM_cc c − cᵀK_J c (D57), (D74).
  double spin_inertia(const Eigen::VectorXd& c, double blades) const {
    const double s = std::sin(p.angle_of_attack);
    return p.hub_inertia + blades * (rotary_inertia + s * s * c.dot(beam_mass.asDiagonal() * c) -
                                     c.dot(tension * c));
  }
  double vertical_momentum(const Eigen::VectorXd& x, double blades) const {
    const Eigen::VectorXd cdot = velocities(x, static_cast<int>(beam_mass.size()));
    return total_mass(blades) * x[state_index::kClimbRate] +
           blades * std::cos(p.angle_of_attack) * mass_coupling.dot(cdot);
  }
  double angular_momentum(const Eigen::VectorXd& x, double blades) const {
    const int n = static_cast<int>(beam_mass.size());
    return spin_inertia(coordinates(x, n), blades) * x[state_index::kAngularVelocity] -
           blades * std::sin(p.angle_of_attack) * moment_coupling.dot(velocities(x, n));
  }
  double energy(const Eigen::VectorXd& x, double blades) const {
    const int n = static_cast<int>(beam_mass.size());
    const Eigen::VectorXd c = coordinates(x, n), cdot = velocities(x, n);
    const double hdot = x[state_index::kClimbRate], omega = x[state_index::kAngularVelocity];
    const double blade_kinetic = 0.5 * cdot.dot(beam_mass.asDiagonal() * cdot) +
                                 hdot * std::cos(p.angle_of_attack) * mass_coupling.dot(cdot) -
                                 omega * std::sin(p.angle_of_attack) * moment_coupling.dot(cdot);
    return 0.5 * total_mass(blades) * hdot * hdot + 0.5 * spin_inertia(c, blades) * omega * omega +
           blades * (blade_kinetic + 0.5 * c.dot(stiffness * c)) +
           p.gravity * (total_mass(blades) * x[state_index::kHeight] +
                        blades * std::cos(p.angle_of_attack) * mass_coupling.dot(c));
  }
};

struct Drifts {
  double angular = 0.0, vertical = 0.0, energy = 0.0;
};

// Max relative drift over one second, air off and no inputs, of the hand invariants with the
// factor `blades` (the model's own N_b is 3): p_θ constant, p_h + m g t constant, E constant.
Drifts drifts(const HubBeamSystem& system, double blades, double step) {
  const HandInvariants hand(system);
  Eigen::VectorXd x = testing::excited_state(system);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
  const double p_theta0 = hand.angular_momentum(x, blades);
  const double p_h0 = hand.vertical_momentum(x, blades);
  const double e0 = hand.energy(x, blades);
  const double kinetic_scale = 0.5 * p_theta0 * x[state_index::kAngularVelocity];
  const double weight = hand.total_mass(blades) * hand.p.gravity;
  RungeKutta4 rk4(system);
  Drifts d;
  const int steps = static_cast<int>(std::round(1.0 / step));
  for (int i = 1; i <= steps; ++i) {
    rk4.step(u, step, x);
    const double t = i * step;
    const double expected_h = p_h0 - weight * t;
    d.angular = std::max(d.angular, std::abs(hand.angular_momentum(x, blades) / p_theta0 - 1.0));
    d.vertical = std::max(d.vertical, std::abs(hand.vertical_momentum(x, blades) - expected_h) /
                                          std::max(std::abs(expected_h), weight * t));
    d.energy = std::max(d.energy, std::abs(hand.energy(x, blades) - e0) / kinetic_scale);
  }
  return d;
}

// The model's momenta (D29) and energy are the hand ones with N_b = 3, and over a second
// without air or torque p_θ, p_h + m g t (and, for assumed modes, E) are conserved to the
// integrator's accuracy with the N_b = 3 factors, while the same trajectory violates the N_b = 1
// expressions by far more: the factors sit where the Lagrangian puts them.
TEST(BladeCount, InvariantsHoldWithTheirBladeCountFactors) {
  for (bool stiffening : {false, true}) {
    Parameters p = testing::without_air(testing::paper_parameters());
    p.centrifugal_stiffening = stiffening;
    const std::shared_ptr<const AerodynamicModel> three = blade_elements(p, 3);
    const FiniteDifferenceBeam fd(p, three, 11);
    const AssumedModesBeam am(p, three, 4);
    for (const HubBeamSystem* system :
         {static_cast<const HubBeamSystem*>(&fd), static_cast<const HubBeamSystem*>(&am)}) {
      const std::string name =
          std::string(to_string(system->method())) + ", stiffening " + (stiffening ? "on" : "off");
      ASSERT_EQ(system->num_blades(), 3);
      EXPECT_DOUBLE_EQ(system->total_mass(), p.hub_mass + 3.0 * p.beam_mass());
      const HandInvariants hand(*system);
      const Eigen::VectorXd x = testing::excited_state(*system);
      const Eigen::VectorXd momentum = system->generalized_momentum(x);
      EXPECT_NEAR(momentum[0], hand.vertical_momentum(x, 3.0), 1e-12 * std::abs(momentum[0]))
          << name;
      EXPECT_NEAR(momentum[1], hand.angular_momentum(x, 3.0), 1e-12 * std::abs(momentum[1]))
          << name;
      EXPECT_NEAR(system->energy(x), hand.energy(x, 3.0), 1e-12 * std::abs(system->energy(x)))
          << name;

      // Stiffened FD needs a fine step for RK4's error on p_θ (see invariants_test.cpp).
      const double factor = stiffening && system == &fd ? 1.0 / 16.0 : 0.5;
      const double step = std::min(1e-4, factor * testing::rk4_max_stable_step(*system));
      const Drifts right = drifts(*system, 3.0, step);
      const Drifts wrong = drifts(*system, 1.0, step);
      std::printf(
          "%s: drift of p_theta %.2e (N_b = 1's: %.2e), p_h %.2e (%.2e), energy %.2e "
          "(%.2e)\n",
          name.c_str(), right.angular, wrong.angular, right.vertical, wrong.vertical, right.energy,
          wrong.energy);
      EXPECT_LT(right.angular, 1e-9) << name;
      EXPECT_LT(right.vertical, 1e-9) << name;
      EXPECT_GT(wrong.angular, 1e-6) << name;   // measured 1.5e-5 to 7e-5
      EXPECT_GT(wrong.vertical, 1e-3) << name;  // measured 0.3 to 3
      if (system == &am) {  // FD conserves energy only to its truncation error (D29)
        EXPECT_LT(right.energy, 1e-9) << name;
        EXPECT_GT(wrong.energy, 1e-4) << name;  // measured 4e-3 and 1.4e-2
      }
    }
  }
}

// An exact identity of (D74): the Lagrangian and the generalized forces of N_b blades on a hub
// (m_H, I_H) driven by (F, T) are N_b times those of one blade on a hub (m_H/N_b, I_H/N_b) driven
// by (F/N_b, T/N_b), when each blade's loads depend on its own motion only (no inflow). So the
// two have the same ẋ, the same Jacobian, input matrices in the ratio 1/N_b, the same trim
// deflection and acceleration with N_b times the torque and force, and the same trajectory — with
// air, with flexible blades, with or without stiffening.
TEST(BladeCount, ThreeBladesAreOneBladeOnAThirdOfTheHub) {
  for (bool stiffening : {false, true}) {
    Parameters p = testing::paper_parameters();
    p.centrifugal_stiffening = stiffening;
    Parameters third = p;
    third.hub_mass /= 3.0;
    third.hub_inertia /= 3.0;
    const FiniteDifferenceBeam rotor(p, blade_elements(p, 3), 11);
    const FiniteDifferenceBeam blade(third, blade_elements(third, 1), 11);
    const auto rotor_ws = rotor.make_workspace(), blade_ws = blade.make_workspace();
    const int n = rotor.num_states();
    Eigen::VectorXd x = testing::excited_state(rotor);
    const Eigen::Vector2d u(2.0, 0.3), u_third = u / 3.0;  // [N], [N·m]

    Eigen::VectorXd f_rotor(n), f_blade(n);
    rotor.derivative(x, u, f_rotor, *rotor_ws);
    blade.derivative(x, u_third, f_blade, *blade_ws);
    EXPECT_LT((f_rotor - f_blade).norm(), 1e-12 * f_rotor.norm()) << "stiffening " << stiffening;

    Eigen::MatrixXd a_rotor(n, n), a_blade(n, n), b_rotor(n, 2), b_blade(n, 2);
    rotor.state_jacobian(x, u, a_rotor, *rotor_ws);
    blade.state_jacobian(x, u_third, a_blade, *blade_ws);
    EXPECT_LT((a_rotor - a_blade).norm(), 1e-12 * a_rotor.norm());
    rotor.input_matrix(x, b_rotor, *rotor_ws);
    blade.input_matrix(x, b_blade, *blade_ws);
    EXPECT_LT((3.0 * b_rotor - b_blade).norm(), 1e-12 * b_blade.norm());

    for (bool hold : {false, true}) {
      TrimState trim_rotor, trim_blade;
      rotor.trim(80.0, 0.5, hold, trim_rotor, *rotor_ws);
      blade.trim(80.0, 0.5, hold, trim_blade, *blade_ws);
      EXPECT_LT((trim_rotor.beam_coordinates - trim_blade.beam_coordinates).norm(),
                1e-12 * trim_blade.beam_coordinates.norm());
      EXPECT_NEAR(trim_rotor.hub_acceleration, trim_blade.hub_acceleration, 1e-12);
      EXPECT_NEAR(trim_rotor.torque, 3.0 * trim_blade.torque, 1e-12 * trim_rotor.torque);
      EXPECT_NEAR(trim_rotor.force, 3.0 * trim_blade.force, 1e-12 * std::abs(trim_rotor.force));
    }

    Eigen::VectorXd y = x;
    RungeKutta4 rk4_rotor(rotor), rk4_blade(blade);
    const double step = 0.5 * testing::rk4_max_stable_step(rotor);
    for (int i = 0; i < 2000; ++i) {
      rk4_rotor.step(u, step, x);
      rk4_blade.step(u_third, step, y);
    }
    EXPECT_LT((x - y).norm(), 1e-10 * x.norm()) << "stiffening " << stiffening;
  }
}

// A very stiff blade makes the rotor rigid: with the air off and a constant torque T the hub
// spins up at T / (I_H + N_b J_0), J_0 = ρA [(r+L)³ − r³]/3, and falls freely. (N_b = 1's
// inertia would spin it up 1.9 times faster.)
TEST(BladeCount, StiffBladesSpinUpLikeARigidRotor) {
  Parameters p = testing::without_air(testing::paper_parameters());
  p.youngs_modulus *= 1e6;
  const AssumedModesBeam rotor(p, blade_elements(p, 3), 2);
  Eigen::VectorXd x = initial_state(rotor, InitialConditions{.tip_deflection = 0.0});
  const Eigen::Vector2d u(0.0, 0.2);  // T [N·m]
  const double rotary = p.mass_per_length() *
                        (std::pow(p.hub_radius + p.length, 3) - std::pow(p.hub_radius, 3)) / 3.0;
  const double rigid_acceleration = u[1] / (p.hub_inertia + 3.0 * rotary);  // [rad/s²]
  RungeKutta4 rk4(rotor);
  const double step = std::min(1e-4, 0.5 * testing::rk4_max_stable_step(rotor));
  const int steps = static_cast<int>(std::round(0.5 / step));
  for (int i = 0; i < steps; ++i) rk4.step(u, step, x);
  const double t = steps * step;
  EXPECT_NEAR(x[state_index::kAngularVelocity] / (rigid_acceleration * t), 1.0, 1e-5);
  EXPECT_NEAR(x[state_index::kHeight] / (-0.5 * p.gravity * t * t), 1.0, 1e-5);
}

// The hover speed (D17) with N_b blades: N_b blades' lift carries the hub and N_b blades,
//   ω_hover² = 6 (m_H + N_b m_b) g / (N_b ρ_f c C_L [(r+L)³ − r³]),
// exact for the blade element without inflow in hover (φ = 0, C_L = 2πα); the hover point there
// has thrust (m_H + N_b m_b) g and needs no force.
TEST(BladeCount, HoverSpeedCarriesTheHubAndEveryBlade) {
  const Parameters p = testing::paper_parameters();
  const double lift_coefficient = 2.0 * std::numbers::pi * p.angle_of_attack;
  const double cubes = std::pow(p.hub_radius + p.length, 3) - std::pow(p.hub_radius, 3);
  for (int blades : {1, 3, 5}) {
    const FiniteDifferenceBeam rotor(p, blade_elements(p, blades), 21);
    const double weight = (p.hub_mass + blades * p.beam_mass()) * p.gravity;
    const double expected =
        std::sqrt(6.0 * weight / (blades * p.air_density * p.chord * lift_coefficient * cubes));
    const double omega = hover_angular_velocity(rotor);
    EXPECT_NEAR(omega / expected, 1.0, 1e-10) << blades << " blades";
    const HoverPoint point = hover_point(rotor, omega, 0.0);
    EXPECT_NEAR(point.thrust / weight, 1.0, 1e-10) << blades << " blades";
  }
}

// The steady climb rate with N_b blades (D73): N_b times one blade's thrust at that climb rate
// (from the one-blade model, no inflow) equals the weight of the hub and N_b blades.
TEST(BladeCount, SteadyClimbCarriesTheHubAndEveryBlade) {
  Parameters p = testing::paper_parameters();
  p.angle_of_attack = 8.0 * kDegree;
  const FiniteDifferenceBeam three(p, blade_elements(p, 3), 21);
  const FiniteDifferenceBeam one(p, blade_elements(p, 1), 21);
  const double omega = 90.0;  // [rad/s]
  const double climb = steady_climb_rate(three, omega);
  const double weight = (p.hub_mass + 3.0 * p.beam_mass()) * p.gravity;
  EXPECT_GT(climb, 0.0);
  EXPECT_NEAR(3.0 * hover_point(one, omega, climb).thrust / weight, 1.0, 1e-8) << climb;
}

// With the hub held (D62), (D73) the blade does not know how many others there are: the fixed-hub
// and rotating frequencies and the static deflection at a given speed are one blade's; the
// torque and thrust are N_b times one blade's. With the hub free the frequencies do change:
// N_b blades load the hub N_b times as much (D26), so the highest frequency of the free rotor
// at rest, computed in O(n) from the Schur form, is the dense generalized eigenvalue of
// (diag(0, 0, N_b K), M) built from the N_b-blade mass matrix.
TEST(BladeCount, HubHeldFactsDoNotDependOnTheBladeCount) {
  for (bool stiffening : {false, true}) {
    Parameters p = testing::paper_parameters();
    p.centrifugal_stiffening = stiffening;
    const FiniteDifferenceBeam one(p, blade_elements(p, 1), 21);
    const FiniteDifferenceBeam three(p, blade_elements(p, 3), 21);
    EXPECT_EQ(one.natural_frequencies(), three.natural_frequencies());
    RotatingFrequencies f1(one), f3(three);
    EXPECT_EQ(f1.frequencies(100.0), f3.frequencies(100.0));
    const HoverPoint h1 = hover_point(one, 80.0, 0.0), h3 = hover_point(three, 80.0, 0.0);
    EXPECT_EQ(h1.tip_deflection, h3.tip_deflection);
    EXPECT_NEAR(h3.thrust, 3.0 * h1.thrust, 1e-12 * h3.thrust);
    EXPECT_NEAR(h3.torque, 3.0 * h1.torque, 1e-12 * h3.torque);

    for (const FiniteDifferenceBeam* rotor : {&one, &three}) {
      const int n = rotor->num_beam_coordinates();
      const Eigen::MatrixXd mass = rotor->mass_matrix(Eigen::VectorXd::Zero(n));
      Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(n + 2, n + 2);
      stiffness.bottomRightCorner(n, n) = rotor->num_blades() * rotor->stiffness_matrix();
      const Eigen::VectorXcd eigenvalues = mass.lu().solve(stiffness).eigenvalues();
      const double highest = std::sqrt(eigenvalues.cwiseAbs().maxCoeff());
      EXPECT_NEAR(rotor->highest_frequency() / highest, 1.0, 1e-10) << rotor->num_blades();
    }
    EXPECT_NE(one.highest_frequency(), three.highest_frequency());
  }
}

// The O(n) arrow solve is the dense solve of the symmetric N_b-blade mass matrix, and the
// Jacobian is the central differences of ẋ, with N_b = 3, uniform inflow and stiffening (the
// N_b-fold Coriolis, tension and ∂M_θθ/∂c terms of the θ row).
TEST(BladeCount, ArrowSolveAndJacobianWithThreeBlades) {
  Parameters p = testing::paper_parameters();
  p.centrifugal_stiffening = true;
  const FiniteDifferenceBeam rotor(p, blade_elements(p, 3, InflowKind::uniform), 11);
  const Eigen::VectorXd x = testing::excited_state(rotor);
  const int n = rotor.num_beam_coordinates();
  const Eigen::VectorXd c = HandInvariants::coordinates(x, n);
  Eigen::VectorXd rhs(n + 2), arrow(n + 2);
  for (int i = 0; i < n + 2; ++i) rhs[i] = std::cos(1.0 + i);
  rotor.solve_mass_matrix(c, rhs, arrow);
  const Eigen::VectorXd dense = rotor.mass_matrix(c).lu().solve(rhs);
  EXPECT_LT((arrow - dense).norm(), 1e-12 * dense.norm());
  EXPECT_LT((rotor.mass_matrix(c) - rotor.mass_matrix(c).transpose()).norm(), 1e-15);
  // Step 1e-3: the tension makes f strongly non-polynomial in c on the default step's scale
  // (centrifugal_stiffening_test.cpp).
  testing::expect_jacobian_matches_differences(rotor, x, Eigen::Vector2d(0.5, 0.1), 1e-3);
}

// The SDRE controller (docs/model.md §10) designs on the N_b-blade model through the Dynamics
// interface: on a new configuration's model (stiffening, blade elements with BEMT) with three
// blades it brings the speed into ±2 % of 80 rad/s within 1 s from rest and keeps reducing the
// error, while the rotor settles into its steady climb (D73) at that speed.
TEST(BladeCount, SdreTracksTheSpeedOfAThreeBladedRotor) {
  const RunConfig config = parse_run_config(
      "", "test",
      {"control.mode=sdre", "control.omega_ref=80", "rotor.blades=3", "beam.alpha_deg=5",
       "discretization.method=assumed-modes", "discretization.modes=2", "time.end=3"});
  const auto plant = make_discretization(config.parameters, config.discretization);
  ASSERT_EQ(plant->num_blades(), 3);
  const auto controller = make_controller(config, *plant, {});
  testing::HubTrace trace;
  const RunOutcome outcome = run_case(config, *plant, *controller, trace);
  ASSERT_TRUE(outcome.simulation.ok()) << outcome.simulation.message;
  ASSERT_NEAR(trace.time.back(), 3.0, 1e-9);
  // summary.json states the hub's and three blades' mass, and their hover speed.
  const Parameters& p = config.parameters;
  EXPECT_DOUBLE_EQ(outcome.summary["derived"]["total_mass"].get<double>(),
                   p.hub_mass + 3.0 * p.beam_mass());
  EXPECT_DOUBLE_EQ(outcome.summary["derived"]["hover_angular_velocity"].get<double>(),
                   hover_angular_velocity(*plant));
  const auto error_at = [&](double t) {
    std::size_t i = 0;
    while (i + 1 < trace.time.size() && trace.time[i] < t) ++i;
    return std::abs(trace.speed[i] - 80.0) / 80.0;
  };
  for (std::size_t i = 0; i < trace.time.size(); ++i) {
    if (trace.time[i] >= 1.0)
      ASSERT_LT(std::abs(trace.speed[i] - 80.0) / 80.0, 0.02) << trace.time[i];
  }
  EXPECT_LT(error_at(3.0), error_at(1.5));
  EXPECT_LT(error_at(1.5), error_at(1.0));
  // The climb rate approaches the steady climb at 80 rad/s (thrust = (m_H + 3 m_b) g).
  const double steady = steady_climb_rate(*plant, 80.0);
  std::printf("steady climb rate %.4f m/s; climb rate at 1.5 s %.4f, at 3 s %.4f m/s\n", steady,
              trace.climb_rate[trace.climb_rate.size() / 2], trace.climb_rate.back());
  EXPECT_LT(std::abs(trace.climb_rate.back() - steady),
            std::abs(trace.climb_rate[trace.climb_rate.size() / 2] - steady));
}

}  // namespace
}  // namespace rotorbeam
