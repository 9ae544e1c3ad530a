// Finite differences and assumed modes are two discretizations of one continuum: an
// open-loop run's tip deflection at t = 1 s must agree better and better as N and n grow.

#include <gtest/gtest.h>

#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/simulation/simulation.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

double tip_at_one_second(DiscretizationMethod method, int nodes, int modes) {
  const Parameters p = testing::paper_parameters();  // α = 5°, air on
  const auto system = make_discretization(
      p, testing::paper_discretization({.method = method, .nodes = nodes, .modes = modes}));
  ConstantInput spin_up(0.0, 0.5);  // T = 0.5 N·m
  NullRecorder nothing;
  SimulationOptions options;
  options.time.end = 1.0;
  const SimulationSummary summary =
      simulate(*system, spin_up, initial_state(*system, InitialConditions{}), options, nothing);
  EXPECT_TRUE(summary.ok()) << summary.message;
  return system->deflection(summary.final_state, p.length);
}

TEST(DiscretizationAgreement, FiniteDifferencesAndAssumedModesConvergeToEachOther) {
  constexpr DiscretizationMethod fd = DiscretizationMethod::finite_difference;
  constexpr DiscretizationMethod am = DiscretizationMethod::assumed_modes;
  const double fd21 = tip_at_one_second(fd, 21, 1);
  const double fd41 = tip_at_one_second(fd, 41, 1);
  const double fd81 = tip_at_one_second(fd, 81, 1);
  const double am2 = tip_at_one_second(am, 21, 2);
  const double am4 = tip_at_one_second(am, 21, 4);
  const double am8 = tip_at_one_second(am, 21, 8);
  const double coarse = std::abs(fd21 - am2), middle = std::abs(fd41 - am4),
               fine = std::abs(fd81 - am8);
  EXPECT_GT(coarse, middle);
  EXPECT_GT(middle, fine);
  EXPECT_LT(fine, 0.01 * std::abs(am8));
  // The FD error itself shrinks at (about) second order against the converged modal value.
  EXPECT_GT(std::abs(fd41 - am8) / std::abs(fd81 - am8), 3.0);
}

}  // namespace
}  // namespace rotorbeam
