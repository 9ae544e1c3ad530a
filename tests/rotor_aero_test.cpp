// The building blocks of blade-element rotor aerodynamics (docs/model.md §13): polars and their
// CSV reader, uniform momentum inflow with the vortex-ring curve, and BEMT per annulus.
// Expected values come from closed forms written out here, never from the code's output.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "rotorbeam/aero/bemt.hpp"
#include "rotorbeam/aero/momentum_inflow.hpp"
#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/polar_csv.hpp"

namespace rotorbeam {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;  // [rad]

// The message of the InputError (or RunError) that `action` throws; fails the test if it
// throws nothing or something else.
template <class Error, class Action>
std::string message_of(Action&& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  } catch (const std::exception& other) {
    ADD_FAILURE() << "unexpected exception: " << other.what();
    return {};
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ------------------------------------------------------------------------------------------
// Polars

TEST(FlatPlatePolar, IsThePapersTwoPiAlphaAndSineSquaredDrag) {
  const FlatPlatePolar polar;
  for (const double degrees : {-5.0, -1.0, 0.0, 0.5, 1.0, 3.0, 5.0}) {
    const double alpha = degrees * kDegree;
    const PolarCoefficients c = polar.coefficients(alpha);
    // The formulas themselves: equal to rounding (a few ulps of C ~ 0.5).
    EXPECT_NEAR(c.lift, 2.0 * kPi * alpha, 1e-15);
    EXPECT_NEAR(c.drag, 1.28 * std::sin(alpha) * std::sin(alpha), 1e-16);
    EXPECT_DOUBLE_EQ(c.lift_slope, 2.0 * kPi);
    EXPECT_NEAR(c.drag_slope, 2.56 * std::sin(alpha) * std::cos(alpha), 1e-15);
  }
  // Small angle: the thin-airfoil slope 2π and C_D = O(α²) (1.28 α² to relative O(α²)).
  const double small = 1e-3;
  EXPECT_NEAR(polar.lift_coefficient(small) / small, 2.0 * kPi, 1e-14);
  EXPECT_NEAR(polar.drag_coefficient(small) / (1.28 * small * small), 1.0, small * small);
}

TEST(LinearPolar, MatchesItsFormulaAndSlopes) {
  const double a = 5.7, alpha0 = -2.0 * kDegree, cd0 = 0.011, cd1 = 0.02, cd2 = 0.9;
  const LinearPolar polar(a, alpha0, cd0, cd1, cd2);
  for (const double alpha : {-0.2, -0.05, 0.0, 0.07, 0.3}) {
    const PolarCoefficients c = polar.coefficients(alpha);
    EXPECT_NEAR(c.lift, a * (alpha - alpha0), 1e-15);
    EXPECT_NEAR(c.drag, cd0 + cd1 * alpha + cd2 * alpha * alpha, 1e-16);
    EXPECT_DOUBLE_EQ(c.lift_slope, a);
    EXPECT_NEAR(c.drag_slope, cd1 + 2.0 * cd2 * alpha, 1e-16);
  }
  EXPECT_THROW(LinearPolar(std::nan(""), 0.0, 0.01), InputError);
  EXPECT_THROW(polar.coefficients(std::numeric_limits<double>::infinity()), RunError);
}

TablePolar small_table(OutOfRangePolicy policy) {
  return TablePolar({-10.0 * kDegree, 0.0, 4.0 * kDegree, 12.0 * kDegree}, {-1.0, 0.0, 0.44, 1.1},
                    {0.02, 0.008, 0.010, 0.05}, policy, "small");
}

TEST(TablePolar, IsExactAtTheRowsAndLinearBetween) {
  const TablePolar polar = small_table(OutOfRangePolicy::error);
  const PolarTable& t = polar.table();
  for (std::size_t i = 0; i < t.angles.size(); ++i) {
    // Exact at the rows: the interpolation weights are exactly 0 and 1 there.
    EXPECT_EQ(polar.lift_coefficient(t.angles[i]), t.lift[i]);
    EXPECT_EQ(polar.drag_coefficient(t.angles[i]), t.drag[i]);
  }
  for (std::size_t k = 0; k + 1 < t.angles.size(); ++k) {
    const double width = t.angles[k + 1] - t.angles[k];
    const double lift_slope = (t.lift[k + 1] - t.lift[k]) / width;
    const double drag_slope = (t.drag[k + 1] - t.drag[k]) / width;
    for (const double fraction : {0.1, 0.25, 0.5, 0.9}) {
      const double alpha = t.angles[k] + fraction * width;
      // Linear between rows; 1e-15 is a few ulps of coefficients of order 1.
      EXPECT_NEAR(polar.lift_coefficient(alpha), t.lift[k] + fraction * (t.lift[k + 1] - t.lift[k]),
                  1e-15);
      EXPECT_NEAR(polar.drag_coefficient(alpha), t.drag[k] + fraction * (t.drag[k + 1] - t.drag[k]),
                  1e-16);
      // Piecewise-constant slopes: the segment's (to rounding of the difference quotient).
      EXPECT_NEAR(polar.lift_slope(alpha), lift_slope, 1e-13);
      EXPECT_NEAR(polar.drag_slope(alpha), drag_slope, 1e-14);
    }
  }
  // At an interior row the slope is that of the segment above it; at the last row, the last.
  EXPECT_NEAR(polar.lift_slope(0.0), 0.44 / (4.0 * kDegree), 1e-12);
  EXPECT_NEAR(polar.lift_slope(12.0 * kDegree), (1.1 - 0.44) / (8.0 * kDegree), 1e-12);
}

TEST(TablePolar, RefusesAnglesOutsideTheTableWithTheAngleInDegrees) {
  const TablePolar polar = small_table(OutOfRangePolicy::error);
  const std::string message = message_of<RunError>([&] { polar.coefficients(15.0 * kDegree); });
  EXPECT_TRUE(contains(message, "15 deg")) << message;
  EXPECT_TRUE(contains(message, "[-10, 12] deg")) << message;
  EXPECT_THROW(polar.coefficients(-10.0001 * kDegree), RunError);
  EXPECT_THROW(polar.coefficients(std::nan("")), RunError);
  EXPECT_DOUBLE_EQ(polar.angle_range().lowest, -10.0 * kDegree);
  EXPECT_DOUBLE_EQ(polar.angle_range().highest, 12.0 * kDegree);
}

TEST(TablePolar, ClampsToTheEndRowsWithZeroSlopes) {
  const TablePolar polar = small_table(OutOfRangePolicy::clamp);
  const PolarCoefficients high = polar.coefficients(40.0 * kDegree);
  EXPECT_EQ(high.lift, 1.1);
  EXPECT_EQ(high.drag, 0.05);
  EXPECT_EQ(high.lift_slope, 0.0);
  EXPECT_EQ(high.drag_slope, 0.0);
  const PolarCoefficients low = polar.coefficients(-90.0 * kDegree);
  EXPECT_EQ(low.lift, -1.0);
  EXPECT_EQ(low.drag, 0.02);
  EXPECT_TRUE(std::isinf(polar.angle_range().highest));
}

TEST(TablePolar, RefusesBadTables) {
  const double nan = std::nan("");
  EXPECT_THROW(TablePolar({0.0}, {0.0}, {0.01}), InputError);                    // one row
  EXPECT_THROW(TablePolar({0.0, 0.1}, {0.0, 0.5}, {0.01}), InputError);          // sizes
  EXPECT_THROW(TablePolar({0.0, 0.0}, {0.0, 0.5}, {0.01, 0.01}), InputError);    // not increasing
  EXPECT_THROW(TablePolar({0.1, 0.0}, {0.0, 0.5}, {0.01, 0.01}), InputError);    // decreasing
  EXPECT_THROW(TablePolar({0.0, 0.1}, {0.0, nan}, {0.01, 0.01}), InputError);    // NaN
  EXPECT_THROW(TablePolar({0.0, 0.1}, {0.0, 0.5}, {0.01, 5000.0}), InputError);  // implausible
  const std::string message = message_of<InputError>([] {
    TablePolar({0.0, 0.1, 0.1}, {0.0, 0.5, 0.6}, {0.01, 0.01, 0.01});
  });
  EXPECT_TRUE(contains(message, "row 3")) << message;
}

// ------------------------------------------------------------------------------------------
// Polar CSV

TEST(PolarCsv, ReadsHeaderCommentsBlankLinesAndCrLf) {
  const std::string text =
      "\xEF\xBB\xBF# a polar\r\n"
      "alpha_deg, cl, cd   # header\r\n"
      "\r\n"
      "-10, -1.0, 0.02\r\n"
      "  0 ,0, 0.008\r\n"
      "# interior comment\n"
      "+4.0,\t0.44, 1.0e-2\n"
      "12, 1.1, 0.05";
  const PolarTable table = parse_polar_csv(text, "test.csv");
  ASSERT_EQ(table.angles.size(), 4u);
  EXPECT_DOUBLE_EQ(table.angles[0], -10.0 * kDegree);  // degrees in, radians out
  EXPECT_DOUBLE_EQ(table.angles[2], 4.0 * kDegree);
  EXPECT_EQ(table.lift[2], 0.44);
  EXPECT_EQ(table.drag[2], 0.01);
  EXPECT_EQ(table.drag[3], 0.05);
}

// Each malformed input gives a one-line InputError naming the file and the line.
TEST(PolarCsv, NamesFileAndLineForEveryProblem) {
  struct Case {
    const char* text;
    const char* line;  // "file:line:" prefix expected
    const char* words;
  };
  const Case cases[] = {
      {"0, 0, 0.01\n1; 0.1; 0.01\n", "f.csv:2:", "1 column, expected 3"},
      {"0, 0, 0.01\n1, 0.1\n", "f.csv:2:", "2 columns"},
      {"0, 0, 0.01\n1, 0.1, 0.01, 7\n", "f.csv:2:", "4 columns"},
      {"a,b,c\n0, zero, 0.01\n1, 0.1, 0.01\n",
       "f.csv:2:", "column 2 (C_L) = \"zero\" is not a number"},
      {"0, 0, 0.01\n1, 0.1, 0.01x\n", "f.csv:2:", "column 3 (C_D) = \"0.01x\" is not a number"},
      {"0, 0, 0.01\n\n1, nan, 0.01\n", "f.csv:3:", "is not finite"},
      {"0, 0, 0.01\n1, 0.1, inf\n", "f.csv:2:", "is not finite"},
      {"0, 0, 0.01\n1, 0.1, 1e999\n", "f.csv:2:", "outside the range of a double"},
      {"0, 0, 0.01\n1, , 0.01\n", "f.csv:2:", "column 2 (C_L) is empty"},
      {"# c\n0, 0, 0.01\n2, 0.2, 0.01\n1, 0.1, 0.01\n", "f.csv:4:", "does not increase"},
      {"0, 0, 0.01\n0, 0.1, 0.01\n", "f.csv:2:", "does not increase"},
      {"170, 0, 0.01\n190, 0.1, 0.01\n", "f.csv:2:", "outside [-180, 180]"},
      {"alpha, cl, cd\n# one row only\n5, 0.5, 0.01\n", "f.csv:3:", "at least 2"},
      {"alpha, cl, cd\nbeta, cl, cd\n", "f.csv:2:", "is not a number"},
      {"alpha, cl\n", "f.csv:1:", "2 columns"},
  };
  for (const Case& c : cases) {
    const std::string message = message_of<InputError>([&] { parse_polar_csv(c.text, "f.csv"); });
    EXPECT_EQ(message.rfind(c.line, 0), 0u) << c.text << " -> " << message;
    EXPECT_TRUE(contains(message, c.words)) << c.text << " -> " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  const std::string empty =
      message_of<InputError>([] { parse_polar_csv("# nothing\n\n", "f.csv"); });
  EXPECT_TRUE(contains(empty, "f.csv: no data rows")) << empty;
}

TEST(PolarCsv, MissingFileIsAnInputErrorNamingIt) {
  const std::string message =
      message_of<InputError>([] { read_polar_csv("/nonexistent/dir/polar.csv"); });
  EXPECT_TRUE(contains(message, "/nonexistent/dir/polar.csv")) << message;
  EXPECT_TRUE(contains(message, "does not exist")) << message;
  EXPECT_THROW(read_polar_csv(std::filesystem::temp_directory_path()), InputError);
  // A device would be read forever (it hung before this check): refused at once.
  const std::string device = message_of<InputError>([] { read_polar_csv("/dev/zero"); });
  EXPECT_TRUE(contains(device, "/dev/zero: is not a regular file")) << device;
}

TEST(PolarCsv, ReadsAFileIntoATablePolar) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("rotor_aero_test_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream file(path);
    file << "alpha, cl, cd\n-5, -0.5, 0.012\n5, 0.5, 0.012\n";
  }
  const TablePolar polar = read_polar_csv(path, OutOfRangePolicy::clamp);
  std::filesystem::remove(path);
  EXPECT_EQ(polar.name(), path.filename().string());
  EXPECT_NEAR(polar.lift_coefficient(2.5 * kDegree), 0.25, 1e-15);
  EXPECT_EQ(polar.lift_coefficient(10.0 * kDegree), 0.5);  // clamped
}

// The shipped NACA 0012 table (data/polars/naca0012.csv, Sheldahl & Klimas 1981, Re 3.6e5).
TEST(PolarCsv, ShippedNaca0012TableIsTheSymmetricSectionOfItsSource) {
  const TablePolar polar =
      read_polar_csv(std::filesystem::path(ROTORBEAM_SOURCE_DIR) / "data/polars/naca0012.csv");
  const PolarTable& t = polar.table();
  EXPECT_DOUBLE_EQ(t.angles.front(), -kPi);
  EXPECT_DOUBLE_EQ(t.angles.back(), kPi);
  // Values quoted in the file's source (0 deg: C_L = 0, C_D = 0.0079; 10 deg: 0.9811, 0.0184).
  EXPECT_EQ(polar.lift_coefficient(0.0), 0.0);
  EXPECT_EQ(polar.drag_coefficient(0.0), 0.0079);
  EXPECT_NEAR(polar.lift_coefficient(10.0 * kDegree), 0.9811, 1e-15);
  EXPECT_NEAR(polar.drag_coefficient(10.0 * kDegree), 0.0184, 1e-16);
  // A symmetric section: C_L odd, C_D even in the angle (rows mirrored exactly).
  for (std::size_t i = 0; i < t.angles.size(); ++i) {
    const std::size_t mirror = t.angles.size() - 1 - i;
    EXPECT_NEAR(t.angles[mirror], -t.angles[i], 1e-15);
    if (std::abs(t.angles[i]) < kPi) {
      EXPECT_EQ(t.lift[mirror], -t.lift[i]) << t.angles[i] / kDegree;
    }
    EXPECT_EQ(t.drag[mirror], t.drag[i]);
  }
  // Attached flow: lift slope about 0.11 per degree (6.3/rad), near thin-airfoil theory's 2π.
  EXPECT_NEAR(polar.lift_slope(2.0 * kDegree), 0.11 / kDegree, 1e-12);
}

// ------------------------------------------------------------------------------------------
// Momentum inflow

// A model rotor like the paper's: R = r + L = 1.1 m, sea-level air.
constexpr double kDensity = 1.184;         // [kg/m³]
const double kDiscArea = kPi * 1.1 * 1.1;  // [m²]

double hover_velocity_of(double thrust) { return std::sqrt(thrust / (2.0 * kDensity * kDiscArea)); }

// Leishman's vortex-ring fit as printed (Principles of Helicopter Aerodynamics, 2nd ed.,
// §2.14) and the stated blend: v_i/v_h = P(x)/κ + c x, c = (P(−2)/κ − 1)/2.
double leishman_fit(double x) {
  return 1.15 - 1.125 * x - 1.372 * x * x - 1.718 * x * x * x - 0.655 * x * x * x * x;
}
double blended_vortex_ring_ratio(double x) {
  const double c = (leishman_fit(-2.0) / 1.15 - 1.0) / 2.0;
  return leishman_fit(x) / 1.15 + c * x;
}

TEST(MomentumInflow, HoverVelocityIsTheClosedForm) {
  for (const double thrust : {1e-6, 0.3, 12.0, 5e4}) {
    // √(T/(2ρA)) to 1e-10 relative: the closed form, a few roundings apart.
    EXPECT_NEAR(hover_induced_velocity(thrust, kDensity, kDiscArea) / hover_velocity_of(thrust),
                1.0, 1e-10);
    EXPECT_NEAR(hover_induced_velocity(-thrust, kDensity, kDiscArea) / hover_velocity_of(thrust),
                -1.0, 1e-10);
    EXPECT_NEAR(momentum_inflow(thrust, 0.0, kDensity, kDiscArea).induced_velocity /
                    hover_velocity_of(thrust),
                1.0, 1e-10);
  }
  EXPECT_THROW(hover_induced_velocity(1.0, 0.0, kDiscArea), InputError);
  EXPECT_THROW(momentum_inflow(1.0, 0.0, kDensity, -1.0), InputError);
  EXPECT_THROW(momentum_inflow(std::nan(""), 0.0, kDensity, kDiscArea), InputError);
}

TEST(MomentumInflow, ClimbAndWindmillBranchesAreTheClosedForms) {
  const double thrust = 12.0;  // [N]
  const long double v_h = hover_velocity_of(thrust);
  for (const double x : {1e-6, 0.3, 1.0, 5.0, 100.0}) {  // climb, V_c = x v_h
    const double climb_speed = x * static_cast<double>(v_h);
    const long double half = 0.5L * climb_speed;
    const long double expected = -half + std::sqrt(half * half + v_h * v_h);  // textbook form
    const MomentumInflow inflow = momentum_inflow(thrust, climb_speed, kDensity, kDiscArea);
    EXPECT_EQ(inflow.branch, InflowBranch::climb);
    // 1e-10 relative: the code's cancellation-free form against the textbook form in long
    // double (which loses at most log10(4x²) ≈ 4.6 of its 19 digits at x = 100).
    EXPECT_NEAR(inflow.induced_velocity / static_cast<double>(expected), 1.0, 1e-10) << "x = " << x;
    // T = 2ρA (V_c + v_i) v_i and the ideal power T (V_c + v_i).
    const double v = inflow.induced_velocity;
    EXPECT_NEAR(2.0 * kDensity * kDiscArea * (climb_speed + v) * v / thrust, 1.0, 1e-10);
    EXPECT_NEAR(ideal_power(thrust, climb_speed, kDensity, kDiscArea) /
                    static_cast<double>(thrust * (half + std::sqrt(half * half + v_h * v_h))),
                1.0, 1e-10);
  }
  for (const double x : {-2.0 - 1e-6, -2.5, -3.0, -10.0, -1000.0}) {  // windmill, V_c = x v_h
    const double climb_speed = x * static_cast<double>(v_h);
    const long double half = 0.5L * climb_speed;
    const long double expected = -half - std::sqrt(half * half - v_h * v_h);
    const MomentumInflow inflow = momentum_inflow(thrust, climb_speed, kDensity, kDiscArea);
    EXPECT_EQ(inflow.branch, InflowBranch::windmill);
    // The long-double textbook form loses log10(x²) ≈ 6 digits at x = −1000 (13 remain); at
    // x = −2 − 1e-6 its square root is ill-conditioned (relative error ~ ε_ld/1e-6 ≈ 1e-13).
    EXPECT_NEAR(inflow.induced_velocity / static_cast<double>(expected), 1.0, 1e-10) << "x = " << x;
    const double v = inflow.induced_velocity;
    EXPECT_NEAR(-2.0 * kDensity * kDiscArea * (climb_speed + v) * v / thrust, 1.0, 1e-9)
        << "x = " << x;
  }
}

TEST(MomentumInflow, VortexRingStateIsTheBlendedLeishmanFit) {
  const double thrust = 12.0;
  const double v_h = hover_velocity_of(thrust);
  EXPECT_NEAR(blended_vortex_ring_ratio(0.0), 1.0, 1e-15);   // joins the climb branch: P(0) = κ
  EXPECT_NEAR(blended_vortex_ring_ratio(-2.0), 1.0, 1e-15);  // and the windmill branch's 1
  for (const double x : {-0.01, -0.5, -1.0, -1.446, -1.9}) {
    const MomentumInflow inflow = momentum_inflow(thrust, x * v_h, kDensity, kDiscArea);
    EXPECT_EQ(inflow.branch, InflowBranch::vortex_ring);
    EXPECT_NEAR(inflow.induced_velocity / (v_h * blended_vortex_ring_ratio(x)), 1.0, 1e-13) << x;
  }
  // The blend's correction c x is small: at most 2.3 % of v_h, at x = −2.
  EXPECT_NEAR(leishman_fit(-2.0) / 1.15, 1.0226, 1e-4);
}

// Sampled ever closer to x = V_c/v_h = 0 and −2 from both sides, the jump goes to zero:
// like δ at x = 0 (both sides Lipschitz, slopes −1/2 and −0.967) and like √δ at x = −2 (the
// windmill branch's square root).
TEST(MomentumInflow, IsContinuousAcrossTheVortexRingBoundaries) {
  const double thrust = 12.0;
  const double v_h = hover_velocity_of(thrust);
  const auto ratio = [&](double x) {
    return momentum_inflow(thrust, x * v_h, kDensity, kDiscArea).induced_velocity / v_h;
  };
  double previous_jump_at_zero = std::numeric_limits<double>::infinity();
  double previous_jump_at_two = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 12; ++k) {
    const double delta = std::pow(10.0, -k);
    const double jump_at_zero = std::abs(ratio(delta) - ratio(-delta));
    const double jump_at_two = std::abs(ratio(-2.0 + delta) - ratio(-2.0 - delta));
    std::printf("  delta = 1e-%02d: jump at x = 0: %.3e, at x = -2: %.3e (v_i/v_h)\n", k,
                jump_at_zero, jump_at_two);
    // Slopes 0.5 and 0.967 give 1.467 δ; 1e-14 covers the rounding of v_i/v_h ≈ 1.
    EXPECT_LE(jump_at_zero, 1.5 * delta + 1e-14) << delta;
    // √δ from the windmill side, 4.1 δ from the fit's slope at −2, plus rounding: that of
    // x = V_c/v_h (a few ε) enters the square root as ~ε/√δ.
    EXPECT_LE(jump_at_two, std::sqrt(delta) + 5.0 * delta + 1e-15 / std::sqrt(delta) + 1e-14)
        << delta;
    EXPECT_LT(jump_at_zero, previous_jump_at_zero);
    EXPECT_LT(jump_at_two, previous_jump_at_two);
    previous_jump_at_zero = jump_at_zero;
    previous_jump_at_two = jump_at_two;
  }
  EXPECT_NEAR(ratio(0.0), 1.0, 1e-15);
  EXPECT_NEAR(ratio(-2.0), 1.0, 1e-15);
}

TEST(MomentumInflow, NegativeThrustIsTheMirroredRotor) {
  for (const double thrust : {0.5, 12.0, 300.0}) {
    for (const double climb_speed : {-9.0, -2.1, -0.4, 0.0, 0.7, 5.0}) {
      const MomentumInflow up = momentum_inflow(thrust, -climb_speed, kDensity, kDiscArea);
      const MomentumInflow down = momentum_inflow(-thrust, climb_speed, kDensity, kDiscArea);
      EXPECT_EQ(down.induced_velocity, -up.induced_velocity);  // v_i(−T, V_c) = −v_i(T, −V_c)
      EXPECT_EQ(down.by_thrust, up.by_thrust);
      EXPECT_EQ(down.by_climb_speed, up.by_climb_speed);
      EXPECT_TRUE(down.mirrored);
      EXPECT_FALSE(up.mirrored);
    }
  }
}

TEST(MomentumInflow, ZeroThrustInducesNothingAndNothingIsNaN) {
  for (const double climb_speed : {-5.0, -1e-300, 0.0, 1e-300, 3.0}) {
    const MomentumInflow inflow = momentum_inflow(0.0, climb_speed, kDensity, kDiscArea);
    EXPECT_EQ(inflow.induced_velocity, 0.0) << climb_speed;
    EXPECT_EQ(inflow.by_climb_speed, 0.0) << climb_speed;
  }
  // ∂v_i/∂T at T = 0: 1/(2ρA|V_c|) from T = 2ρA(V_c + v_i)v_i, and +∞ in hover (v_i ∝ √T).
  EXPECT_NEAR(
      momentum_inflow(0.0, 3.0, kDensity, kDiscArea).by_thrust * 2.0 * kDensity * kDiscArea * 3.0,
      1.0, 1e-14);
  EXPECT_NEAR(
      momentum_inflow(0.0, -5.0, kDensity, kDiscArea).by_thrust * 2.0 * kDensity * kDiscArea * 5.0,
      1.0, 1e-14);
  EXPECT_EQ(momentum_inflow(0.0, 0.0, kDensity, kDiscArea).by_thrust,
            std::numeric_limits<double>::infinity());

  for (const double thrust : {-1e6, -10.0, -1e-12, -1e-300, 0.0, 1e-300, 1e-12, 1.0, 10.0, 1e6}) {
    for (const double climb_speed : {-1e3, -10.0, -1.0, -1e-9, 0.0, 1e-9, 1.0, 10.0, 1e3}) {
      const MomentumInflow inflow = momentum_inflow(thrust, climb_speed, kDensity, kDiscArea);
      EXPECT_TRUE(std::isfinite(inflow.induced_velocity)) << thrust << ", " << climb_speed;
      EXPECT_FALSE(std::isnan(inflow.by_thrust)) << thrust << ", " << climb_speed;
      EXPECT_FALSE(std::isnan(inflow.by_climb_speed)) << thrust << ", " << climb_speed;
    }
  }
}

// The derivatives against central differences on every branch (away from the joins, where
// the curve has kinks). Step h = 1e-5 of the scale: truncation O(h²) ~ 1e-10 and rounding
// ε/h ~ 1e-11 relative, so 1e-7 is a safe margin.
TEST(MomentumInflow, DerivativesMatchCentralDifferences) {
  const double thrust = 12.0;
  const double v_h = hover_velocity_of(thrust);
  for (const double sign : {1.0, -1.0}) {
    for (const double x : {2.0, 0.4, -0.3, -1.0, -1.7, -2.6, -8.0}) {
      const double t = sign * thrust;
      const double climb_speed = sign * x * v_h;
      const MomentumInflow inflow = momentum_inflow(t, climb_speed, kDensity, kDiscArea);
      const double h_thrust = 1e-5 * thrust;
      const double h_speed = 1e-5 * v_h;
      const double by_thrust =
          (momentum_inflow(t + h_thrust, climb_speed, kDensity, kDiscArea).induced_velocity -
           momentum_inflow(t - h_thrust, climb_speed, kDensity, kDiscArea).induced_velocity) /
          (2.0 * h_thrust);
      const double by_speed =
          (momentum_inflow(t, climb_speed + h_speed, kDensity, kDiscArea).induced_velocity -
           momentum_inflow(t, climb_speed - h_speed, kDensity, kDiscArea).induced_velocity) /
          (2.0 * h_speed);
      EXPECT_NEAR(inflow.by_thrust / by_thrust, 1.0, 1e-7) << "T = " << t << ", x = " << x;
      EXPECT_NEAR(inflow.by_climb_speed - by_speed, 0.0, 1e-7) << "T = " << t << ", x = " << x;
      EXPECT_GT(inflow.by_thrust, 0.0);  // more thrust, more inflow, on every branch
    }
  }
}

// Uniform inflow with a blade-element thrust (docs/model.md (D69)): untwisted blade, lift slope a,
// no tip loss, C_T = (σa/2)(θ/3 − λ/2) is affine in v_i; in hover the coupled solution is
// λ = (σa/16)[√(1 + 64θ/(3σa)) − 1].
TEST(CoupledInflow, HoverWithBladeElementThrustIsTheTextbookInflow) {
  const double radius = 1.1, omega = 80.0, solidity = 0.04, slope = 2.0 * kPi;  // [m], [rad/s]
  const double tip_speed = omega * radius;
  for (const double pitch : {2.0 * kDegree, 5.0 * kDegree, 10.0 * kDegree}) {
    const auto thrust = [&](double v) {
      return kDensity * kDiscArea * tip_speed * tip_speed * 0.5 * solidity * slope *
             (pitch / 3.0 - 0.5 * v / tip_speed);
    };
    CoupledInflowOptions options;
    options.tolerance = 1e-14;
    const CoupledInflowSolution solution =
        solve_coupled_inflow(thrust, 0.0, kDensity, kDiscArea, options);
    const double expected =
        solidity * slope / 16.0 * (std::sqrt(1.0 + 64.0 * pitch / (3.0 * solidity * slope)) - 1.0);
    // 1e-10 relative: the tolerance 1e-14 m/s on v_i ~ 2 m/s, plus rounding.
    EXPECT_NEAR(solution.induced_velocity / tip_speed / expected, 1.0, 1e-10) << pitch;
    EXPECT_NEAR(2.0 * expected * expected,
                solution.thrust / (kDensity * kDiscArea * tip_speed * tip_speed),
                1e-10 * expected * expected);  // C_T = 2λ²
    EXPECT_LE(std::abs(solution.residual), 1e-13);
    EXPECT_LT(solution.evaluations, 60);
  }
}

TEST(CoupledInflow, ClimbSolutionAndItsSensitivityAreTheQuadraticsRoot) {
  // T(v) = T0 − k v: v² + V_c v = (T0 − k v)/(2ρA) ⇒ v² + b v − c = 0, b = V_c + k/(2ρA),
  // c = T0/(2ρA): v = (−b + √(b² + 4c))/2, dv/dV_c = (−1 + b/√(b² + 4c))/2.
  const double base_thrust = 40.0, drop = 6.0;  // [N], [N·s/m]
  const auto thrust = [&](double v) { return base_thrust - drop * v; };
  for (const double climb_speed : {0.0, 0.5, 3.0, 20.0}) {
    CoupledInflowOptions options;
    options.tolerance = 1e-13;
    const CoupledInflowSolution solution =
        solve_coupled_inflow(thrust, climb_speed, kDensity, kDiscArea, options);
    const double b = climb_speed + drop / (2.0 * kDensity * kDiscArea);
    const double c = base_thrust / (2.0 * kDensity * kDiscArea);
    const double root = std::sqrt(b * b + 4.0 * c);
    EXPECT_NEAR(solution.induced_velocity, 0.5 * (root - b), 1e-12)
        << climb_speed;  // tolerance + rounding
    // Implicit differentiation with p = V_c: ∂T/∂p = 0, ∂V_c/∂p = 1, ∂T/∂v = −k.
    const double sensitivity = coupled_inflow_sensitivity(solution.inflow, -drop, 0.0, 1.0);
    EXPECT_NEAR(sensitivity, 0.5 * (b / root - 1.0), 1e-10) << climb_speed;
  }
}

TEST(CoupledInflow, ConvergesInTheVortexRingAndRefusesRunawayThrust) {
  const double base_thrust = 40.0, drop = 6.0;
  const auto thrust = [&](double v) { return base_thrust - drop * v; };
  const double v_h = hover_velocity_of(base_thrust);
  for (const double x : {-0.5, -1.0, -1.9, -4.0}) {
    const CoupledInflowSolution solution =
        solve_coupled_inflow(thrust, x * v_h, kDensity, kDiscArea);
    EXPECT_LE(std::abs(solution.residual), 1e-11) << x;  // tolerance 1e-12 m/s plus rounding
    EXPECT_GT(solution.induced_velocity, 0.0);
  }
  const CoupledInflowSolution constant =
      solve_coupled_inflow([](double) { return 12.0; }, 1.5, kDensity, kDiscArea);
  EXPECT_NEAR(constant.induced_velocity,
              momentum_inflow(12.0, 1.5, kDensity, kDiscArea).induced_velocity, 1e-12);
  const CoupledInflowSolution none =
      solve_coupled_inflow([](double) { return 0.0; }, -3.0, kDensity, kDiscArea);
  EXPECT_EQ(none.induced_velocity, 0.0);
  // Thrust growing like v² keeps the inflow (∝ √T) ahead of v: here 2ρA = 9.0 kg/m and
  // inflow ≥ √(100/9) |v| > v, so no balance exists.
  EXPECT_THROW(
      solve_coupled_inflow([](double v) { return 1.0 + 100.0 * v * v; }, 0.0, kDensity, kDiscArea),
      RunError);
  EXPECT_THROW(solve_coupled_inflow([](double) { return std::nan(""); }, 0.0, kDensity, kDiscArea),
               RunError);
}

// ------------------------------------------------------------------------------------------
// Blade-element momentum theory

// A two-bladed rotor of radius 1.1 m at 80 rad/s with solidity σ = N_b c/(πR) = 0.1.
constexpr double kRotorRadius = 1.1;  // [m]
constexpr double kOmega = 80.0;       // [rad/s]
constexpr int kBlades = 2;
constexpr double kSolidity = 0.1;                                // [-]
const double kChord = kSolidity * kPi * kRotorRadius / kBlades;  // [m]

BemtSection section_at(double radius_fraction, double pitch, double climb_speed = 0.0) {
  BemtSection s;
  s.radius = radius_fraction * kRotorRadius;
  s.rotor_radius = kRotorRadius;
  s.num_blades = kBlades;
  s.chord = kChord;
  s.pitch = pitch;
  s.tangential_speed = kOmega * s.radius;
  s.climb_speed = climb_speed;
  s.air_density = kDensity;
  return s;
}

BemtOptions without_tip_loss() {
  BemtOptions options;
  options.tip_loss = false;
  return options;
}

// Hover and climb without tip loss, linear lift a = 2π, no drag: the small-angle BEMT
// (φ ≈ tan φ, cos φ ≈ 1) has λ(r̄) = −(σa/16 − λ_c/2) + √((σa/16 − λ_c/2)² + σaθr̄/8), which
// in hover (λ_c = 0) is docs/model.md (D69): λ = (σa/16)[√(1 + 32θr̄/(σa)) − 1]. The exact-angle
// equation s(θ − atan t) = 2t(t − t_c)/√(1 + t²) (t = tan φ = λ/r̄, t_c = λ_c/r̄,
// s = σa/(4r̄)) against its small-angle form s(θ − t) = 2t(t − t_c) gives, to first order,
//   d = (λ − λ_sa)/λ_sa = φ² (s/3 + t0 − t_c)/(s + 4t0 − 2t_c) (1 + O(φ²)),  t0 = λ_sa/r̄,
// a coefficient between 1/4 and 1/3. So the relative difference is bounded by φ²/3 and
// shrinks like φ² with the pitch.
void expect_small_angle_limit(double climb_inflow_ratio) {
  const LinearPolar polar(2.0 * kPi, 0.0, 0.0);
  const double sigma_a = kSolidity * 2.0 * kPi;
  double previous_difference[3] = {1.0, 1.0, 1.0};
  for (const double pitch_degrees : {8.0, 4.0, 2.0}) {
    const double pitch = pitch_degrees * kDegree;
    int station = 0;
    for (const double r_bar : {0.4, 0.6, 0.9}) {
      const double climb_speed = climb_inflow_ratio * kOmega * kRotorRadius;
      const BemtSolution exact =
          solve_bemt_section(section_at(r_bar, pitch, climb_speed), polar, without_tip_loss());
      const double lambda = (climb_speed + exact.induced_velocity) / (kOmega * kRotorRadius);
      const double q = sigma_a / 16.0 - 0.5 * climb_inflow_ratio;
      const double lambda_small = -q + std::sqrt(q * q + sigma_a * pitch * r_bar / 8.0);
      const double difference = (lambda - lambda_small) / lambda_small;
      const double phi = exact.inflow_angle;
      const double s = sigma_a / (4.0 * r_bar), t0 = lambda_small / r_bar,
                   tc = climb_inflow_ratio / r_bar;
      const double coefficient = (s / 3.0 + t0 - tc) / (s + 4.0 * t0 - 2.0 * tc);
      std::printf(
          "  lambda_c = %.3f, theta = %.0f deg, r/R = %.1f: phi = %.4f rad, (lambda - "
          "lambda_sa)/lambda_sa"
          " = %.3e, / phi^2 = %.4f (first order: %.4f)\n",
          climb_inflow_ratio, pitch_degrees, r_bar, phi, difference, difference / (phi * phi),
          coefficient);
      EXPECT_GT(difference, 0.0);
      // C = 1/3 from the expansion, with room for its O(φ²) relative correction.
      EXPECT_LE(difference, (1.0 + phi * phi) * phi * phi / 3.0);
      // The first-order coefficient itself, to its O(φ²) correction (observed ≈ 0.36 φ²).
      EXPECT_NEAR(difference / (coefficient * phi * phi), 1.0, phi * phi);
      // Halving the pitch shrinks the difference (about threefold: φ² ∝ θ^1 to θ^2).
      EXPECT_LT(difference, 0.5 * previous_difference[station]);
      previous_difference[station++] = difference;
      // The linear polar and zero drag are what the closed form assumes.
      EXPECT_DOUBLE_EQ(exact.lift_coefficient, 2.0 * kPi * (pitch - phi));
      EXPECT_EQ(exact.drag_coefficient, 0.0);
      EXPECT_EQ(exact.loss_factor, 1.0);
    }
  }
}

TEST(Bemt, HoverMatchesTheSmallAngleInflowToOrderPhiSquared) { expect_small_angle_limit(0.0); }
TEST(Bemt, ClimbMatchesTheSmallAngleInflowToOrderPhiSquared) { expect_small_angle_limit(0.01); }

// At the solution the annulus obeys momentum theory, N_b f_z = 4πρF(V_c + v_i) v_i r_s, and
// F is Prandtl's factor at the returned φ; identities, so 1e-10 (the angle is converged to
// 1e-14 rad, the sums round at 1e-16).
TEST(Bemt, SolutionBalancesMomentumWithPrandtlsFactor) {
  const LinearPolar polar(5.73, -0.5 * kDegree, 0.008, 0.0, 0.6);
  for (const double climb_speed : {0.0, 1.0, 6.0}) {
    for (const double r_bar : {0.2, 0.5, 0.8, 0.95}) {
      const BemtSection s = section_at(r_bar, 9.0 * kDegree, climb_speed);
      const BemtSolution solution = solve_bemt_section(s, polar);
      const double momentum = 4.0 * kPi * kDensity * solution.loss_factor *
                              (climb_speed + solution.induced_velocity) *
                              solution.induced_velocity * s.radius;
      EXPECT_NEAR(kBlades * solution.thrust_per_length / momentum, 1.0, 1e-10)
          << r_bar << ", " << climb_speed;
      const double prandtl = 2.0 / kPi *
                             std::acos(std::exp(-0.5 * kBlades * (kRotorRadius - s.radius) /
                                                (s.radius * std::sin(solution.inflow_angle))));
      EXPECT_NEAR(solution.loss_factor / prandtl, 1.0, 1e-12);
      // Kinematics and docs/model.md (D66)'s resolution of lift and drag.
      EXPECT_NEAR(std::tan(solution.inflow_angle),
                  (climb_speed + solution.induced_velocity) / s.tangential_speed, 1e-14);
      EXPECT_NEAR(solution.angle_of_attack, s.pitch - solution.inflow_angle, 1e-16);
      const double q = 0.5 * kDensity * kChord * solution.relative_speed * solution.relative_speed;
      const double lift = q * solution.lift_coefficient, drag = q * solution.drag_coefficient;
      EXPECT_NEAR(solution.thrust_per_length,
                  lift * std::cos(solution.inflow_angle) - drag * std::sin(solution.inflow_angle),
                  1e-12);
      EXPECT_NEAR(solution.in_plane_force_per_length,
                  lift * std::sin(solution.inflow_angle) + drag * std::cos(solution.inflow_angle),
                  1e-12);
      EXPECT_LT(solution.evaluations, 40);
    }
  }
}

TEST(Bemt, TipLossReducesTheLoadsNearTheTipAndVanishesThere) {
  const LinearPolar polar(2.0 * kPi, 0.0, 0.01);
  double previous_factor = 1.0;
  double previous_ratio = 1.0;
  for (const double r_bar : {0.7, 0.9, 0.99, 0.999, 0.9999, 0.99999}) {
    const BemtSection s = section_at(r_bar, 8.0 * kDegree);
    const BemtSolution with = solve_bemt_section(s, polar);
    const BemtSolution without = solve_bemt_section(s, polar, without_tip_loss());
    const double ratio = with.thrust_per_length / without.thrust_per_length;
    std::printf("  r/R = %.5f: F = %.4f, f_z with/without tip loss = %.4f, in-plane %.4f\n", r_bar,
                with.loss_factor, ratio,
                with.in_plane_force_per_length / without.in_plane_force_per_length);
    EXPECT_LT(with.loss_factor, previous_factor);
    EXPECT_LT(ratio, previous_ratio);
    EXPECT_LT(ratio, 1.0);
    EXPECT_GT(with.induced_velocity, without.induced_velocity);  // the tip vortex's extra inflow
    // F → 0 like √(1 − r̄): arccos(e^{−f}) ≈ √(2f) for small f = (N_b/2)(R − r)/(r sin φ).
    const double f =
        0.5 * kBlades * (kRotorRadius - s.radius) / (s.radius * std::sin(with.inflow_angle));
    if (f < 1e-2) {
      EXPECT_NEAR(with.loss_factor / (2.0 / kPi * std::sqrt(2.0 * f)), 1.0, f);
    }
    previous_factor = with.loss_factor;
    previous_ratio = ratio;
  }
  EXPECT_LT(previous_factor, 0.02);  // at r̄ = 0.99999
  EXPECT_LT(previous_ratio, 0.05);
  // At the tip itself the factor is zero: refused with tip loss, fine without.
  const BemtSection tip = section_at(1.0, 8.0 * kDegree);
  const std::string message = message_of<InputError>([&] { solve_bemt_section(tip, polar); });
  EXPECT_TRUE(contains(message, "tip")) << message;
  EXPECT_GT(solve_bemt_section(tip, polar, without_tip_loss()).thrust_per_length, 0.0);
}

TEST(Bemt, RootLossReducesTheLoadsNearTheRoot) {
  const LinearPolar polar(2.0 * kPi, 0.0, 0.01);
  BemtOptions options = without_tip_loss();
  options.root_loss = true;
  options.root_radius = 0.1;  // [m], the paper's hub radius
  const BemtSection near_root = section_at(0.11 / kRotorRadius, 8.0 * kDegree);
  const BemtSolution with = solve_bemt_section(near_root, polar, options);
  const BemtSolution without = solve_bemt_section(near_root, polar, without_tip_loss());
  EXPECT_LT(with.loss_factor, 1.0);
  EXPECT_LT(with.thrust_per_length, without.thrust_per_length);
  EXPECT_THROW(solve_bemt_section(section_at(0.1 / kRotorRadius, 8.0 * kDegree), polar, options),
               InputError);
}

// A fast climb at zero pitch: the element pushes air up (negative thrust) while the flow
// still goes down through the disc, the windmill branch of momentum theory (v_i ∈ [−V_c/2, 0)).
TEST(Bemt, FastClimbAtZeroPitchIsAWindmillingAnnulus) {
  const LinearPolar polar(2.0 * kPi, 0.0, 0.0);
  BemtSection s = section_at(0.5, 0.0, 5.0);
  s.chord = 0.02;  // lightly loaded: the windmill branch (V_c ≥ 2 |v_h| of the annulus)
  const BemtSolution solution = solve_bemt_section(s, polar, without_tip_loss());
  EXPECT_LT(solution.thrust_per_length, 0.0);
  EXPECT_LT(solution.induced_velocity, 0.0);
  EXPECT_GT(solution.induced_velocity, -0.5 * s.climb_speed);
  const double momentum = 4.0 * kPi * kDensity * (s.climb_speed + solution.induced_velocity) *
                          solution.induced_velocity * s.radius;
  EXPECT_NEAR(s.num_blades * solution.thrust_per_length / momentum, 1.0, 1e-10);
}

// Descent (V_c < 0) goes through the vortex-ring curve: converged, finite, and continuous as
// V_c crosses zero (the loads at ±1e-9 m/s agree to the curve's Lipschitz bound).
TEST(Bemt, DescentIsFiniteAndContinuousThroughHover) {
  const LinearPolar polar(2.0 * kPi, 0.0, 0.01);
  for (const double climb_speed : {-30.0, -8.0, -3.0, -1.0, -0.1}) {
    const BemtSolution solution =
        solve_bemt_section(section_at(0.7, 8.0 * kDegree, climb_speed), polar);
    EXPECT_TRUE(std::isfinite(solution.thrust_per_length)) << climb_speed;
    EXPECT_TRUE(std::isfinite(solution.induced_velocity)) << climb_speed;
  }
  const BemtSolution below = solve_bemt_section(section_at(0.7, 8.0 * kDegree, -1e-9), polar);
  const BemtSolution above = solve_bemt_section(section_at(0.7, 8.0 * kDegree, 1e-9), polar);
  EXPECT_NEAR(below.induced_velocity, above.induced_velocity, 1e-8);
  EXPECT_NEAR(below.thrust_per_length / above.thrust_per_length, 1.0, 1e-8);
}

TEST(Bemt, UsesTablePolarsAndRespectsTheirRange) {
  const TablePolar naca =
      read_polar_csv(std::filesystem::path(ROTORBEAM_SOURCE_DIR) / "data/polars/naca0012.csv");
  const BemtSolution solution = solve_bemt_section(section_at(0.75, 8.0 * kDegree), naca);
  EXPECT_GT(solution.thrust_per_length, 0.0);
  EXPECT_GT(solution.angle_of_attack, 0.0);
  EXPECT_LT(solution.angle_of_attack, 8.0 * kDegree);
  // A table covering only ±2°: the blade at 10° pitch in hover has α_e = 10° at φ_0 = 0.
  const TablePolar narrow({-2.0 * kDegree, 2.0 * kDegree}, {-0.2, 0.2}, {0.01, 0.01},
                          OutOfRangePolicy::error, "narrow");
  const std::string message =
      message_of<RunError>([&] { solve_bemt_section(section_at(0.75, 10.0 * kDegree), narrow); });
  EXPECT_TRUE(contains(message, "narrow")) << message;
  // The same table with clamping extrapolates and solves.
  const TablePolar clamped({-2.0 * kDegree, 2.0 * kDegree}, {-0.2, 0.2}, {0.01, 0.01},
                           OutOfRangePolicy::clamp);
  EXPECT_GT(solve_bemt_section(section_at(0.75, 10.0 * kDegree), clamped).thrust_per_length, 0.0);
}

// The Newton slope and the implicit derivative's partials (docs/model.md (D72)) are analytic:
// against central differences of the residual G itself, with tip and root loss, in hover,
// climb, the vortex-ring state and a windmilling annulus.
TEST(Bemt, ResidualPartialsMatchCentralDifferences) {
  const LinearPolar polar(5.73, -1.0 * kDegree, 0.008, 0.01, 0.6);
  BemtOptions options;
  options.root_loss = true;
  options.root_radius = 0.1;  // [m]
  for (const double climb_speed : {0.0, 2.0, -1.5, -20.0}) {
    for (const double r_bar : {0.15, 0.5, 0.9, 0.99}) {
      const BemtSection s = section_at(r_bar, 8.0 * kDegree, climb_speed);
      for (const double phi : {-0.2, 0.03, 0.08, 0.3}) {
        const BemtResidual r = bemt_residual_partials(s, polar, options, phi);
        EXPECT_DOUBLE_EQ(r.value, bemt_residual(s, polar, options, phi));
        const double h = 1e-6;
        const double by_angle = (bemt_residual(s, polar, options, phi + h) -
                                 bemt_residual(s, polar, options, phi - h)) /
                                (2.0 * h);
        BemtSection plus = s, minus = s;
        const double hu = 1e-6 * s.tangential_speed;
        plus.tangential_speed += hu;
        minus.tangential_speed -= hu;
        const double by_tangential =
            (bemt_residual(plus, polar, options, phi) - bemt_residual(minus, polar, options, phi)) /
            (2.0 * hu);
        plus = minus = s;
        plus.climb_speed += hu;
        minus.climb_speed -= hu;
        const double by_climb =
            (bemt_residual(plus, polar, options, phi) - bemt_residual(minus, polar, options, phi)) /
            (2.0 * hu);
        const double scale = std::abs(s.tangential_speed);  // |G_φ| ~ U_t
        EXPECT_NEAR(r.by_angle, by_angle, 1e-7 * scale)
            << r_bar << " " << climb_speed << " " << phi;
        EXPECT_NEAR(r.by_tangential_speed, by_tangential, 1e-7)
            << r_bar << " " << climb_speed << " " << phi;
        // At V_c = 0 the momentum curve has a kink (slope −1/2 in climb, −0.967 in the vortex
        // ring, momentum_inflow.hpp): there the partial is the climb side's, one-sided.
        if (climb_speed != 0.0) {
          EXPECT_NEAR(r.by_climb_speed, by_climb, 1e-7)
              << r_bar << " " << climb_speed << " " << phi;
        }
      }
    }
  }
}

// The time loop starts each annulus from the previous evaluation's φ: any start in the bracket
// (or none: the small-angle closed form) gives the same φ to the tolerance, and a start at the
// answer needs at most 2 residual evaluations (one Newton step, accepted: |dx| ≤ tolerance).
TEST(Bemt, WarmStartsGiveTheColdStartsAngle) {
  const LinearPolar polar(5.73, 0.0, 0.01, 0.0, 1.0);
  for (const double climb_speed : {0.0, 3.0, -2.0, -30.0}) {
    for (const double r_bar : {0.2, 0.6, 0.97}) {
      const BemtSection s = section_at(r_bar, 10.0 * kDegree, climb_speed);
      const BemtOptions options;
      const BemtAngle cold = solve_bemt_inflow_angle(s, polar, options);
      EXPECT_DOUBLE_EQ(cold.inflow_angle, solve_bemt_section(s, polar, options).inflow_angle);
      EXPECT_NEAR(bemt_residual(s, polar, options, cold.inflow_angle), 0.0,
                  1e-12 * s.tangential_speed);
      for (const double offset : {-1.0, -0.1, -1e-3, 1e-6, 0.0, 1e-3, 0.05, 0.5, 1.5}) {
        const BemtAngle warm =
            solve_bemt_inflow_angle(s, polar, options, cold.inflow_angle + offset);
        EXPECT_NEAR(warm.inflow_angle, cold.inflow_angle, options.angle_tolerance)
            << r_bar << " " << climb_speed << " " << offset;
        if (offset == 0.0) EXPECT_LE(warm.evaluations, 2) << r_bar << " " << climb_speed;
      }
    }
  }
}

// The time loop's solve (solve_bemt_inflow_angle with an InflowStart): a station walked along
// a path of small steps (a time step's stages: U_t and V_c change by ~1e-4 relative, where the
// predictor's one Newton step is accepted by its error bound) broken by large jumps (speed
// doubled, climb reversed, pitch changed: the bound refuses the step and the bracketed solve
// takes over). Every answer must be the root to the tolerance, checked against a solve to
// 1e-15 rad from no start, and G must vanish there; both paths must have been taken. With a
// table polar (not smooth) the fast path is never taken.
TEST(Bemt, PredictedStartsAgreeWithTheRootAlongAPathWithJumps) {
  const LinearPolar polar(5.73, 0.0, 0.01, 0.0, 1.0);
  const TablePolar table(std::vector<double>{-20.0 * kDegree, 0.0, 20.0 * kDegree},
                         std::vector<double>{-2.0, 0.0, 2.0}, std::vector<double>{0.03, 0.01, 0.03},
                         OutOfRangePolicy::clamp);
  BemtOptions options;
  options.angle_tolerance = 1e-13;  // the blade element's
  BemtOptions reference_options;
  reference_options.angle_tolerance = 1e-15;
  for (const Polar* p : {static_cast<const Polar*>(&polar), static_cast<const Polar*>(&table)}) {
    for (const double r_bar : {0.15, 0.6, 0.97, 1.0 - 1e-10}) {
      InflowStart start;
      int fast = 0, slower = 0;
      for (int k = 0; k < 400; ++k) {
        // Smooth drift with a jump every 50 steps.
        const int leg = k / 50;
        const double t = 1e-4 * (k % 50);
        BemtSection s = section_at(r_bar, (leg % 3 == 2 ? 4.0 : 10.0) * kDegree,
                                   (leg % 2 == 0 ? 1.0 : -0.5) * (1.0 + std::sin(30.0 * t)));
        s.tangential_speed *= (leg % 4 == 3 ? 2.0 : 1.0) * (1.0 + t);
        const BemtAngle warm = solve_bemt_inflow_angle(s, *p, options, start);
        const BemtAngle reference = solve_bemt_inflow_angle(s, *p, reference_options);
        EXPECT_NEAR(warm.inflow_angle, reference.inflow_angle, options.angle_tolerance + 1e-15)
            << p->name() << " " << r_bar << " " << k;
        const BemtResidual g = bemt_residual_partials(s, *p, options, warm.inflow_angle);
        EXPECT_LE(std::abs(g.value), 2.0 * options.angle_tolerance * std::abs(g.by_angle))
            << p->name() << " " << r_bar << " " << k;
        EXPECT_EQ(start.inflow_angle, warm.inflow_angle);
        if (warm.fast) EXPECT_LE(warm.evaluations, 3);
        (warm.fast && warm.evaluations == 1 ? fast : slower)++;
      }
      if (p == &polar) {
        // The small steps take one evaluation, the 7 jumps more (the bound refuses the first
        // step); at the tip, with its large curvature, a second step is the rule.
        EXPECT_GE(slower, 7) << r_bar;
        if (r_bar < 0.99) EXPECT_GE(fast, 350) << r_bar;
      } else {
        EXPECT_EQ(fast, 0) << r_bar;
      }
    }
  }
}

// A solve continued from a first Newton step taken elsewhere (BemtNewtonState: what the
// chunked solve of the time loop hands over) ends at the root to the tolerance, as the solve
// from the warm start does, and leaves its answer in the start: from the start's prediction,
// one step by the residual's partials, then the overload with the state.
TEST(Bemt, ContinuedSolveFromAFirstStepEndsAtTheRoot) {
  const LinearPolar polar(5.73, 0.0, 0.01, 0.0, 1.0);
  BemtOptions options;
  options.angle_tolerance = 1e-13;
  BemtOptions reference_options;
  reference_options.angle_tolerance = 1e-15;
  int continued = 0;
  for (const double climb_speed : {0.0, 2.0, -1.0}) {
    for (const double r_bar : {0.15, 0.6, 0.97, 1.0 - 1e-10}) {
      BemtSection s = section_at(r_bar, 8.0 * kDegree, climb_speed);
      InflowStart start;
      solve_bemt_inflow_angle(s, polar, options, start);  // cold
      for (const double change : {1e-6, 1e-4, 1e-2, 0.2}) {
        s.tangential_speed *= 1.0 + change;
        s.climb_speed += change;
        InflowStart plain_start = start;
        const BemtAngle plain = solve_bemt_inflow_angle(s, polar, options, plain_start);
        const double x0 =
            start.inflow_angle +
            start.angle_by_tangential_speed * (s.tangential_speed - start.tangential_speed) +
            start.angle_by_climb_speed * (s.climb_speed - start.climb_speed);
        const BemtResidual g = bemt_residual_partials(s, polar, options, x0);
        const double step = -g.value / g.by_angle;
        const BemtNewtonState state{x0 + step, x0, g.by_angle, start.curvature, std::abs(step)};
        const BemtAngle from_step = solve_bemt_inflow_angle(s, polar, options, start, state);
        const double root = solve_bemt_inflow_angle(s, polar, reference_options).inflow_angle;
        EXPECT_NEAR(from_step.inflow_angle, root, options.angle_tolerance + 1e-15)
            << r_bar << " " << climb_speed << " " << change;
        EXPECT_NEAR(plain.inflow_angle, root, options.angle_tolerance + 1e-15);
        // The start keeps the answer (its sensitivities are those at the last evaluation,
        // a predictor's, which differ between the two paths by O(δ)).
        EXPECT_EQ(start.inflow_angle, from_step.inflow_angle);
        continued += from_step.fast && from_step.evaluations >= 2;
      }
    }
  }
  EXPECT_GT(continued, 10);  // most continuations end in the fast path's second step
}

// The section values a solve hands on for the loads (sin φ, cos φ and the polar at θ − φ,
// carried across the last Newton step) are those at φ itself, to round-off.
TEST(Bemt, CarriedSectionValuesAreThoseAtTheAngle) {
  const LinearPolar polar(5.73, 0.0, 0.01, 0.0, 1.0);
  for (const double climb_speed : {0.0, 3.0, -2.0}) {
    for (const double r_bar : {0.2, 0.6, 0.97}) {
      BemtSection s = section_at(r_bar, 10.0 * kDegree, climb_speed);
      InflowStart start;
      for (int k = 0; k < 3; ++k) {
        s.tangential_speed *= 1.0 + 1e-5;  // k = 0 cold, then the fast path
        const BemtAngle a = solve_bemt_inflow_angle(s, polar, BemtOptions{}, start);
        ASSERT_TRUE(a.has_section_values);
        const PolarCoefficients c = polar.coefficients(s.pitch - a.inflow_angle);
        EXPECT_NEAR(a.sin_inflow_angle, std::sin(a.inflow_angle), 1e-15);
        EXPECT_NEAR(a.cos_inflow_angle, std::cos(a.inflow_angle), 1e-15);
        EXPECT_NEAR(a.coefficients.lift, c.lift, 1e-14);
        EXPECT_NEAR(a.coefficients.drag, c.drag, 1e-14);
      }
    }
  }
}

TEST(Bemt, RefusesInvalidInput) {
  const LinearPolar polar(2.0 * kPi, 0.0, 0.01);
  const BemtSection good = section_at(0.5, 8.0 * kDegree);
  BemtSection s = good;
  s.tangential_speed = 0.0;
  EXPECT_THROW(solve_bemt_section(s, polar), InputError);
  s = good;
  s.chord = -0.1;
  EXPECT_THROW(solve_bemt_section(s, polar), InputError);
  s = good;
  s.num_blades = 0;
  EXPECT_THROW(solve_bemt_section(s, polar), InputError);
  s = good;
  s.radius = 1.2;
  EXPECT_THROW(solve_bemt_section(s, polar), InputError);
  s = good;
  s.pitch = std::nan("");
  EXPECT_THROW(solve_bemt_section(s, polar), InputError);
  s = good;
  s.air_density = 0.0;
  EXPECT_THROW(solve_bemt_section(s, polar), InputError);
  BemtOptions options;
  options.root_loss = true;  // without a root radius
  EXPECT_THROW(solve_bemt_section(good, polar, options), InputError);
}

}  // namespace
}  // namespace rotorbeam
