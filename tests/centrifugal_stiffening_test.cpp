// Centrifugal stiffening (docs/model.md §11, (D55)–(D62)) on both discretizations, against
// exact relations, an independently computed Southwell coefficient, measured convergence
// orders, a high-resolution shooting solution of the static ODE, and the analytic Jacobian
// against difference quotients.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/errors.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

using testing::flat_plate;
using testing::without_air;

constexpr double kDegree = std::numbers::pi / 180.0;

Parameters stiffened(Parameters p = testing::paper_parameters()) {
  p.centrifugal_stiffening = true;
  return p;
}

std::unique_ptr<HubBeamSystem> make(const Parameters& p, bool finite_differences, int size) {
  if (finite_differences) return std::make_unique<FiniteDifferenceBeam>(p, flat_plate(p), size);
  return std::make_unique<AssumedModesBeam>(p, flat_plate(p), size);
}

const char* name(bool finite_differences) { return finite_differences ? "FD" : "AM"; }

// (D62): the softening Ω² sin²α M_cc is proportional to the mass, so with the tension on too
// ω_k²(Ω, α) − ω_k²(Ω, 0) = −Ω² sin²α for every mode and speed.
TEST(CentrifugalStiffening, PitchSofteningIsExactlyMinusOmegaSquaredSinSquaredAlpha) {
  for (const auto& [fd, size] : {std::pair{true, 21}, {true, 41}, {false, 1}, {false, 5}}) {
    Parameters pitched = stiffened();
    pitched.angle_of_attack = 5.0 * kDegree;
    Parameters flat = pitched;
    flat.angle_of_attack = 0.0;
    const auto a = make(pitched, fd, size);
    const auto b = make(flat, fd, size);
    RotatingFrequencies with_pitch(*a), without_pitch(*b);
    const double s2 = std::pow(std::sin(pitched.angle_of_attack), 2);
    for (double speed = 0.0; speed <= 160.0; speed += 10.0) {
      const Eigen::VectorXd wa = with_pitch.squared_frequencies(speed);
      const Eigen::VectorXd wb = without_pitch.squared_frequencies(speed);
      for (Eigen::Index k = 0; k < std::min<Eigen::Index>(3, wa.size()); ++k) {
        EXPECT_NEAR(wa[k] - wb[k], -speed * speed * s2, 1e-9 * std::abs(wb[k]))
            << name(fd) << " " << size << " mode " << k + 1 << " at " << speed << " rad/s";
      }
    }
  }
}

// The clamped-free first mode, written here from its closed form (not the library's), and
// the Rayleigh quotient K₁ = ∫ (L² − x²)/2 Φ'² dx / ∫ Φ² dx at r = 0 by composite Simpson.
double classical_southwell_coefficient() {
  // β L: the first root of 1 + cos z cosh z = 0, by Newton from 1.875.
  double z = 1.875;
  for (int i = 0; i < 50; ++i) {
    const double f = 1.0 + std::cos(z) * std::cosh(z);
    const double df = -std::sin(z) * std::cosh(z) + std::cos(z) * std::sinh(z);
    z -= f / df;
  }
  const double sigma = (std::cosh(z) + std::cos(z)) / (std::sinh(z) + std::sin(z));
  const auto shape = [&](double x) {  // L = 1
    return std::cosh(z * x) - std::cos(z * x) - sigma * (std::sinh(z * x) - std::sin(z * x));
  };
  const auto slope = [&](double x) {
    return z * (std::sinh(z * x) + std::sin(z * x) - sigma * (std::cosh(z * x) - std::cos(z * x)));
  };
  const int panels = 20000;  // Simpson's error ~ h⁴ ≈ 6e-18 of the integrands' scale
  double tension_integral = 0.0, mass_integral = 0.0;
  for (int i = 0; i <= panels; ++i) {
    const double x = double(i) / panels;
    const double weight = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    tension_integral += weight * 0.5 * (1.0 - x * x) * slope(x) * slope(x);
    mass_integral += weight * shape(x) * shape(x);
  }
  return tension_integral / mass_integral;
}

// The one-mode assumed-modes model is the Southwell form exactly:
// ω₁² = ω₁₀² + (K₁ − sin²α) Ω² with K₁ = G₁₁ / M₁₁; at r = 0, K₁ is the classical 1.1933.
TEST(CentrifugalStiffening, OneModeIsTheSouthwellFormWithTheClassicalCoefficient) {
  Parameters p = stiffened();
  p.angle_of_attack = 5.0 * kDegree;
  const double s2 = std::pow(std::sin(p.angle_of_attack), 2);
  std::array<double, 3> coefficients{};
  const std::array<double, 3> radii = {0.0, 0.1, 0.2};
  for (int i = 0; i < 3; ++i) {
    p.hub_radius = radii[i];
    const AssumedModesBeam beam(p, flat_plate(p), 1);
    const double k1 = beam.centrifugal_stiffness_matrix()(0, 0) / beam.beam_mass_diagonal()[0];
    coefficients[i] = k1;
    const double omega10 = beam.natural_frequencies()[0];
    RotatingFrequencies solver(beam);
    for (double speed : {0.0, 30.0, 100.0, 155.2, 400.0}) {
      const double expected = omega10 * omega10 + (k1 - s2) * speed * speed;
      EXPECT_NEAR(solver.squared_frequencies(speed)[0], expected, 1e-12 * expected)
          << "r = " << radii[i] << " at " << speed << " rad/s";
    }
  }
  const double classical = classical_southwell_coefficient();
  std::printf("K1(r = 0): model %.12f, independent Rayleigh quotient %.12f; K1(0.1) %.6f\n",
              coefficients[0], classical, coefficients[1]);
  EXPECT_NEAR(coefficients[0], classical, 1e-10);
  // 1.1933 is given to four decimals: it must round to it.
  EXPECT_NEAR(classical, 1.1933, 0.5e-4);
  // K₁ is linear in r/L: N(x) is linear in r.
  EXPECT_NEAR(coefficients[2] - 2.0 * coefficients[1] + coefficients[0], 0.0, 1e-12);
  EXPECT_GT(coefficients[1], coefficients[0]);
}

// At 100 rad/s, α = 5°: the collocated finite differences converge at second order (observed
// from three meshes, no reference needed); the assumed modes from above as modes are added,
// towards the FD's Richardson extrapolation.
TEST(CentrifugalStiffening, FrequenciesAtSpeedConvergeAtOrderTwoAndModesFromAbove) {
  Parameters p = stiffened();
  p.angle_of_attack = 5.0 * kDegree;
  const double speed = 100.0;
  const std::array<int, 4> meshes = {21, 41, 81, 161};
  std::array<Eigen::VectorXd, 4> fd;
  for (int m = 0; m < 4; ++m) {
    const FiniteDifferenceBeam beam(p, flat_plate(p), meshes[m]);
    fd[m] = RotatingFrequencies(beam).frequencies(speed).head(3);
  }
  Eigen::VectorXd extrapolated(3);
  for (int k = 0; k < 3; ++k) {
    for (int m = 0; m + 2 < 4; ++m) {
      const double order =
          testing::observed_order(fd[m][k] - fd[m + 1][k], fd[m + 1][k] - fd[m + 2][k]);
      std::printf("FD mode %d, N = %d/%d/%d: observed order %.4f\n", k + 1, meshes[m],
                  meshes[m + 1], meshes[m + 2], order);
      EXPECT_NEAR(order, 2.0, 0.15) << "mode " << k + 1 << " from N = " << meshes[m];
    }
    extrapolated[k] = fd[3][k] + (fd[3][k] - fd[2][k]) / 3.0;
  }
  for (int k = 0; k < 3; ++k) {
    double previous = std::numeric_limits<double>::infinity();
    for (int n = k + 1; n <= 10; ++n) {
      const AssumedModesBeam beam(p, flat_plate(p), n);
      const double omega = RotatingFrequencies(beam).frequencies(speed)[k];
      EXPECT_LE(omega, previous * (1.0 + 1e-13)) << "mode " << k + 1 << ", " << n << " modes";
      // A Rayleigh–Ritz value is an upper bound of the exact one.
      EXPECT_GT(omega, extrapolated[k] * (1.0 - 1e-6)) << "mode " << k + 1 << ", " << n;
      previous = omega;
    }
    std::printf(
        "mode %d at 100 rad/s: AM n = 10 %.8f, FD extrapolated %.8f rad/s (AM above by "
        "%.2e relative)\n",
        k + 1, previous, extrapolated[k], previous / extrapolated[k] - 1.0);
  }
}

// The tension only raises the frequencies; for the (non-symmetric) collocated finite
// differences this is what the trim's static-stability shortcut relies on (hub_beam_system.cpp).
TEST(CentrifugalStiffening, TensionNeverLowersTheFiniteDifferenceFrequencies) {
  Parameters p = stiffened();
  p.angle_of_attack = 0.0;
  for (int nodes : {6, 21, 81}) {
    const FiniteDifferenceBeam beam(p, flat_plate(p), nodes);
    RotatingFrequencies solver(beam);
    const double lowest_at_rest = solver.squared_frequencies(0.0)[0];
    for (double speed = 0.0; speed <= 400.0; speed += 20.0) {
      EXPECT_GE(solver.squared_frequencies(speed)[0], lowest_at_rest) << nodes << " at " << speed;
    }
  }
}

// The hub held at Ω, air off: (EI v'')'' − Ω² (N v')' − ρA Ω² sin²α v = −ρA g cos α, by shooting
// with RK4 at 20 000 steps (two homogeneous solutions and a particular one, v(0) = v'(0) = 0,
// v''(L) = v'''(L) = 0). Returns v(L).
double shooting_tip_deflection(const Parameters& p, double speed, bool tension_on = true) {
  const double ei = p.bending_stiffness(), rho_a = p.mass_per_length(), l = p.length;
  const double r = p.hub_radius, s2 = std::pow(std::sin(p.angle_of_attack), 2);
  const double load = -rho_a * p.gravity * std::cos(p.angle_of_attack);
  using State = std::array<double, 4>;  // v, v', v'', v'''
  const auto rhs = [&](double x, const State& y, double q) {
    const double tension = rho_a * (r * (l - x) + 0.5 * (l * l - x * x));
    const double tension_slope = -rho_a * (r + x);
    const double fourth =
        (q + rho_a * speed * speed * s2 * y[0] +
         (tension_on ? speed * speed * (tension_slope * y[1] + tension * y[2]) : 0.0)) /
        ei;
    return State{y[1], y[2], y[3], fourth};
  };
  const auto integrate = [&](State y, double q) {
    const int steps = 20000;
    const double h = l / steps;
    for (int i = 0; i < steps; ++i) {
      const double x = i * h;
      const auto add = [](const State& a, const State& b, double c) {
        return State{a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2], a[3] + c * b[3]};
      };
      const State k1 = rhs(x, y, q);
      const State k2 = rhs(x + 0.5 * h, add(y, k1, 0.5 * h), q);
      const State k3 = rhs(x + 0.5 * h, add(y, k2, 0.5 * h), q);
      const State k4 = rhs(x + h, add(y, k3, h), q);
      for (int j = 0; j < 4; ++j) y[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return y;
  };
  const State a = integrate({0, 0, 1, 0}, 0.0);
  const State b = integrate({0, 0, 0, 1}, 0.0);
  const State c = integrate({0, 0, 0, 0}, load);
  // Choose v''(0) = α, v'''(0) = β with c + α a + β b having v''(L) = v'''(L) = 0.
  const double det = a[2] * b[3] - a[3] * b[2];
  const double alpha = (-c[2] * b[3] + c[3] * b[2]) / det;
  const double beta = (-a[2] * c[3] + a[3] * c[2]) / det;
  return c[0] + alpha * a[0] + beta * b[0];
}

// The trim (D28) with the hub held and no air is the static deflection under gravity at
// constant speed; with stiffening it solves (K + Ω² K_G − Ω² sin²α M_cc) c = −g cos α m_c.
TEST(CentrifugalStiffening, StaticDeflectionAtSpeedConvergesToTheShootingSolution) {
  Parameters p = without_air(stiffened());
  p.angle_of_attack = 5.0 * kDegree;
  const double speed = 100.0;
  const double exact = shooting_tip_deflection(p, speed);
  Parameters unstiffened = p;
  unstiffened.centrifugal_stiffening = false;
  const double exact_without = shooting_tip_deflection(unstiffened, speed, false);
  std::printf("static tip at 100 rad/s: %.10e m with tension, %.10e m without\n", exact,
              exact_without);
  const auto tip = [&](const HubBeamSystem& beam) {
    TrimState trim;
    beam.trim(speed, 0.0, true, trim, *beam.make_workspace());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(beam.num_states());
    for (int k = 0; k < beam.num_beam_coordinates(); ++k)
      x[state_index::beam_coordinate(k)] = trim.beam_coordinates[k];
    return beam.deflection(x, p.length);
  };
  std::array<double, 3> errors{};
  const std::array<int, 3> meshes = {41, 81, 161};
  for (int m = 0; m < 3; ++m)
    errors[m] = tip(FiniteDifferenceBeam(p, flat_plate(p), meshes[m])) - exact;
  for (int m = 0; m + 1 < 3; ++m) {
    const double order = testing::observed_order(errors[m], errors[m + 1]);
    std::printf("FD static tip error N = %d: %.3e, N = %d: %.3e, order %.3f\n", meshes[m],
                errors[m], meshes[m + 1], errors[m + 1], order);
    EXPECT_NEAR(order, 2.0, 0.15);
  }
  // The same without the tension, against the shooting without it: a check of both.
  const double coarse_without =
      tip(FiniteDifferenceBeam(unstiffened, flat_plate(unstiffened), 81)) - exact_without;
  const double fine_without =
      tip(FiniteDifferenceBeam(unstiffened, flat_plate(unstiffened), 161)) - exact_without;
  EXPECT_NEAR(testing::observed_order(coarse_without, fine_without), 2.0, 0.15);
  double previous = std::numeric_limits<double>::infinity();
  for (int n = 1; n <= 10; ++n) {
    const double error = std::abs(tip(AssumedModesBeam(p, flat_plate(p), n)) - exact);
    if (n % 2 == 1) {  // the even modes add little to a load this smooth: compare odd counts
      EXPECT_LT(error, previous) << n << " modes";
      previous = error;
    }
    if (n == 10) {
      std::printf("AM n = 10 static tip error %.3e (relative %.2e)\n", error,
                  error / std::abs(exact));
    }
  }
  // The shooting solution itself against the unstiffened closed form at Ω = 0:
  // v(L) = q L⁴ / (8 EI).
  const double q = -p.mass_per_length() * p.gravity * std::cos(p.angle_of_attack);
  EXPECT_NEAR(shooting_tip_deflection(p, 0.0), q / (8.0 * p.bending_stiffness()), 1e-12);
}

// The analytic ∂f/∂x with the tension on: a spinning, deflected, vibrating, climbing state with
// air, against Richardson-extrapolated central differences; B against differences in u.
TEST(CentrifugalStiffening, StateJacobianAndInputMatrixMatchDifferenceQuotients) {
  for (const auto& [fd, size] : {std::pair{true, 11}, {false, 3}}) {
    const auto beam = make(stiffened(), fd, size);
    const int n = beam->num_states();
    Eigen::VectorXd x = Eigen::VectorXd::Random(n) * 0.01;
    x[state_index::kClimbRate] = 0.7;
    x[state_index::kAngularVelocity] = 90.0;
    Eigen::VectorXd u(2);
    u << 3.0, 0.4;
    SCOPED_TRACE(std::string(name(fd)) + " " + std::to_string(size));
    // With the tension, J(c) = … − cᵀ K_J c makes f strongly non-polynomial in c on the scale
    // of the default step 1e-2 (c ~ 1e-2 here): the O(h⁴) remainder of the extrapolated
    // differences reaches 2e-8 relative. At 1e-3 it is 1e-4 of that, and rounding
    // (|f| ~ 1e6 · 1e-16 / 1e-3) stays below the 1e-8 relative bound.
    testing::expect_jacobian_matches_differences(*beam, x, u, 1e-3);
    const auto workspace = beam->make_workspace();
    Eigen::MatrixXd input_matrix(n, 2);
    beam->input_matrix(x, input_matrix, *workspace);
    for (int j = 0; j < 2; ++j) {
      Eigen::VectorXd up = u, down = u, fp(n), fm(n);
      up[j] += 1.0;
      down[j] -= 1.0;
      beam->derivative(x, up, fp, *workspace);
      beam->derivative(x, down, fm, *workspace);
      const Eigen::VectorXd numeric = (fp - fm) / 2.0;
      EXPECT_LT((input_matrix.col(j) - numeric).norm(), 1e-9 * numeric.norm());
    }
  }
}

// M(q) with the new J(c) (D57): the arrow solve equals the dense solve, and p_θ = (M q̇)_θ
// is J(c) θ̇ − sin α s_cᵀ ċ with J(c) = I_H + J₀ + sin²α cᵀ M_cc c − cᵀ K_J c.
TEST(CentrifugalStiffening, SpinInertiaCarriesTheTensionTerm) {
  for (const auto& [fd, size] : {std::pair{true, 11}, {false, 4}}) {
    const auto beam = make(stiffened(), fd, size);
    const auto plain = make(testing::paper_parameters(), fd, size);
    const int n = beam->num_beam_coordinates();
    const Eigen::VectorXd c = Eigen::VectorXd::Random(n) * 0.05;
    const Eigen::MatrixXd m = beam->mass_matrix(c);
    const Eigen::MatrixXd m0 = plain->mass_matrix(c);
    const double tension = c.dot(beam->spin_tension_matrix() * c);
    EXPECT_GT(tension, 0.0);
    EXPECT_NEAR(m(1, 1), m0(1, 1) - tension, 1e-13 * m0(1, 1));
    EXPECT_LT((m - m0).norm() - std::abs(m(1, 1) - m0(1, 1)), 1e-15);
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(n + 2);
    Eigen::VectorXd arrow(n + 2);
    beam->solve_mass_matrix(c, rhs, arrow);
    const Eigen::VectorXd dense = m.lu().solve(rhs);
    EXPECT_LT((arrow - dense).norm(), 1e-12 * dense.norm()) << name(fd);
    // cᵀ K_J c of v = x² is the midpoint rule (D61a) of ∫ N v'² dx (the difference quotient
    // of x² is exact at the midpoints): with f = N (2x)² / ρA = 4r x² − 4r x³ + 2x² − 2x⁴, a
    // quartic, the Euler–Maclaurin series of the midpoint rule ends after two terms:
    //   M = ρA [ ∫f − (h²/24) (f'(1) − f'(0)) + (7 h⁴/5760) (f'''(1) − f'''(0)) ],
    // ∫f = r/3 + 4/15, f'(1) − f'(0) = −4r − 4, f'''(1) − f'''(0) = −48.
    if (fd) {
      const auto* fd_beam = dynamic_cast<const FiniteDifferenceBeam*>(beam.get());
      const Parameters& p = beam->parameters();
      const double r = p.hub_radius, h = fd_beam->node_spacing();
      const Eigen::VectorXd parabola =
          fd_beam->coordinates_from_shape([](double x) { return x * x; });
      const double expected =
          p.mass_per_length() * (r / 3.0 + 4.0 / 15.0 - h * h / 24.0 * (-4.0 * r - 4.0) +
                                 7.0 * std::pow(h, 4) / 5760.0 * (-48.0));
      const double computed = parabola.dot(beam->spin_tension_matrix() * parabola);
      EXPECT_NEAR(computed, expected, 1e-13 * expected);
    }
  }
}

// Past the unstiffened divergence Ω = ω₁₀ / sin α the stiffened beam still has a trim, and it
// is an equilibrium of f (hub held). The unstiffened model refuses, and says why.
TEST(CentrifugalStiffening, TrimExistsPastTheUnstiffenedDivergence) {
  for (const auto& [fd, size] : {std::pair{true, 21}, {false, 3}}) {
    Parameters p = stiffened();
    p.angle_of_attack = 15.0 * kDegree;
    const auto beam = make(p, fd, size);
    const double divergence = beam->natural_frequencies()[0] / std::sin(p.angle_of_attack);
    const double speed = 1.5 * divergence;
    TrimState trim;
    const auto workspace = beam->make_workspace();
    beam->trim(speed, 0.0, true, trim, *workspace);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(beam->num_states());
    x[state_index::kAngularVelocity] = speed;
    for (int k = 0; k < beam->num_beam_coordinates(); ++k)
      x[state_index::beam_coordinate(k)] = trim.beam_coordinates[k];
    Eigen::VectorXd u(2), f(beam->num_states());
    u << trim.force, trim.torque;
    beam->derivative(x, u, f, *workspace);
    f[state_index::kAngle] = 0.0;
    double scale = 0.0;  // the largest single acceleration term: the tension's
    for (int k = 0; k < beam->num_beam_coordinates(); ++k)
      scale = std::max(scale, std::abs(trim.beam_coordinates[k]) * speed * speed);
    EXPECT_LT(f.lpNorm<Eigen::Infinity>(), 1e-9 * scale) << name(fd);

    Parameters off = p;
    off.centrifugal_stiffening = false;
    const auto unstiffened = make(off, fd, size);
    try {
      unstiffened->trim(speed, 0.0, true, trim, *unstiffened->make_workspace());
      ADD_FAILURE() << "no divergence without stiffening";
    } catch (const RunError& error) {
      EXPECT_NE(std::string(error.what()).find("no centrifugal stiffening"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace rotorbeam
