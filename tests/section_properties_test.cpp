// Blade properties along the span (docs/model.md (D81)–(D87)): the table's evaluation and
// exact integrals, a uniform table against the uniform keys, a tapered beam against an
// independent Rayleigh–Ritz solution with the convergence order of each discretization, and the
// stiffness-proportional damping: its rate of energy loss, its first-mode damping ratio, the
// Jacobian.

#include "rotorbeam/model/section_properties.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"
#include "rotorbeam/model/quadrature.hpp"
#include "rotorbeam/simulation/rk4.hpp"
#include "test_support.hpp"

namespace rotorbeam {
namespace {

// The paper's strip tapered linearly: m = m₀ (1 − 0.5 ξ), EI = EI₀ (1 − 0.6 ξ), with a third
// station in the middle (on the line) so that the tables' pieces are exercised.
SectionProperties tapered(const Parameters& p) {
  SectionProperties s;
  s.span_fraction = {0.0, 0.5, 1.0};
  for (double xi : s.span_fraction) {
    s.mass_per_length.push_back(p.density * p.area * (1.0 - 0.5 * xi));
    s.flatwise_stiffness.push_back(p.youngs_modulus * p.area_moment * (1.0 - 0.6 * xi));
    s.edgewise_stiffness.push_back(100.0 * p.youngs_modulus * p.area_moment);
    s.chord.push_back(p.chord);
    s.twist.push_back(0.0);
  }
  return s;
}

Parameters with_table(Parameters p, const SectionProperties& table) {
  p.sections = std::make_shared<const SectionProperties>(table);
  return p;
}

TEST(SectionProperties, InterpolatesAndIntegratesExactly) {
  SectionProperties s;
  s.span_fraction = {0.0, 0.25, 1.0};
  s.mass_per_length = {2.0, 1.0, 3.0};
  s.flatwise_stiffness = {4.0, 4.0, 1.0};
  s.edgewise_stiffness = {5.0, 5.0, 5.0};
  s.chord = {0.1, 0.1, 0.1};
  s.twist = {0.0, 0.1, 0.2};
  s.validate();
  EXPECT_DOUBLE_EQ(s.mass_at(0.125), 1.5);
  EXPECT_DOUBLE_EQ(s.mass_at(0.625), 2.0);
  EXPECT_DOUBLE_EQ(s.mass_at(-1.0), 2.0);              // constant past the ends
  EXPECT_DOUBLE_EQ(s.structural_twist_at(0.25), 0.1);  // default: the aerodynamic twist
  // ∫₀¹ m = ½·0.25·(2+1) + ½·0.75·(1+3); ∫₀¹ m ξ by pieces in closed form.
  EXPECT_NEAR(s.mass_integral(0.0, 1.0), 0.375 + 1.5, 1e-15);
  const double first = 0.25 * 0.25 * (2.0 / 6.0 + 1.0 / 3.0);  // ∫₀^¼ (2 − 4ξ) ξ dξ
  // ∫_¼¹ (1 + (8/3)(ξ − ¼)) ξ dξ
  const double second = (1.0 - 2.0 / 3.0) * (1.0 - 0.0625) / 2.0 + (8.0 / 9.0) * (1.0 - 1.0 / 64.0);
  EXPECT_NEAR(s.mass_moment_integral(0.0, 1.0, 0.0), first + second, 1e-15);
  EXPECT_NEAR(s.mass_moment_integral(0.0, 1.0, 0.5), first + second + 0.5 * 1.875, 1e-15);
  EXPECT_NEAR(s.flatwise_stiffness_integral(0.1, 0.6),
              0.15 * 4.0 + 0.35 * (4.0 + (4.0 - 0.35 * 4.0)) / 2.0, 1e-15);
  EXPECT_FALSE(s.is_uniform());
  EXPECT_TRUE(SectionProperties::uniform(1.0, 2.0, 0.1).is_uniform());
}

TEST(SectionProperties, RefusesWhatIsNotABlade) {
  const SectionProperties good = SectionProperties::uniform(1.0, 2.0, 0.1);
  const auto refuses = [](SectionProperties s, const char* what) {
    try {
      s.validate();
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(what), std::string::npos) << error.what();
    }
  };
  SectionProperties s = good;
  s.span_fraction = {0.0};
  refuses(s, "at least 2");
  s = good, s.span_fraction = {0.1, 1.0};
  refuses(s, "start at 0");
  s = good, s.span_fraction = {0.0, 0.9};
  refuses(s, "end at 1");
  s = good, s.span_fraction = {0.0, 0.6, 0.5, 1.0}, s.mass_per_length = {1, 1, 1, 1};
  refuses(s, "span_fraction");
  s = good, s.mass_per_length[1] = 0.0;
  refuses(s, "mass_per_length");
  s = good, s.flatwise_stiffness[0] = -1.0;
  refuses(s, "flatwise_stiffness");
  s = good, s.edgewise_stiffness[0] = NAN;
  refuses(s, "edgewise_stiffness");
  s = good, s.chord.pop_back();
  refuses(s, "chord");
  Parameters p;
  p.damping_ratio = -0.1;
  EXPECT_THROW(p.validate(), InputError);
}

std::unique_ptr<HubBeamSystem> beam(const Parameters& p, bool finite_differences, int size) {
  if (finite_differences)
    return std::make_unique<FiniteDifferenceBeam>(p, testing::flat_plate(p), size);
  return std::make_unique<AssumedModesBeam>(p, testing::flat_plate(p), size);
}

// A uniform table is the uniform beam: the frequencies and a run's state to 1e-12 (the table's
// path computes the same numbers in another order; the assumed modes by Ritz on the modes).
TEST(SectionProperties, UniformTableReproducesTheUniformKeys) {
  for (bool stiffening : {false, true})
    for (bool fd : {true, false}) {
      Parameters keys;
      keys.centrifugal_stiffening = stiffening;
      const Parameters table = with_table(
          keys,
          SectionProperties::uniform(keys.mass_per_length(), keys.bending_stiffness(), keys.chord));
      const int size = fd ? 21 : 4;
      const auto a = beam(keys, fd, size), b = beam(table, fd, size);
      const Eigen::VectorXd wa = a->natural_frequencies(), wb = b->natural_frequencies();
      // The FD operator M⁻¹K is not symmetric and its condition grows as N⁴ (about 1e5 here):
      // one ulp of difference in K's entries (the table's EI(x) against the key's EI) moves
      // its lowest eigenvalue by up to κ·ε ≈ 1e-11, by how much depends on the compiler's
      // flags (0 in Release, 2.8e-12 under the sanitizers' -O1). The symmetric AM problem is
      // well conditioned.
      const double frequency_tolerance = fd ? 1e-10 : 1e-12;
      for (Eigen::Index i = 0; i < wa.size(); ++i)
        EXPECT_NEAR(wb[i], wa[i], frequency_tolerance * wa[i])
            << (fd ? "FD" : "AM") << " mode " << i + 1;
      Eigen::VectorXd xa = testing::excited_state(*a), xb = testing::excited_state(*b);
      ASSERT_LT((xa - xb).norm(), 1e-12 * xa.norm());
      RungeKutta4 rk_a(*a), rk_b(*b);
      const Eigen::VectorXd u = Eigen::Vector2d(0.1, 0.5);
      const double step = 0.5 * testing::rk4_max_stable_step(*a);
      for (int i = 0; i < 400; ++i) {
        rk_a.step(u, step, xa);
        rk_b.step(u, step, xb);
      }
      EXPECT_LT((xa - xb).norm(), 1e-12 * xa.norm()) << (fd ? "FD" : "AM") << " " << stiffening;
    }
}

// The reference: Rayleigh–Ritz on φ_k = ξ² P_k(2ξ − 1), k < K (clamped at the root, complete),
// integrated exactly by Gauss–Legendre (polynomial integrands), independent of both
// discretizations. Returns ω [rad/s], lowest first.
Eigen::VectorXd ritz_reference(const Parameters& p, int basis_size) {
  const SectionProperties& s = *p.sections;
  const QuadratureRule rule = gauss_legendre(2 * basis_size + 8, 0.0, 1.0);
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(basis_size, basis_size), stiffness = mass;
  Eigen::VectorXd value(basis_size), curvature(basis_size);
  for (Eigen::Index q = 0; q < rule.points.size(); ++q) {
    const double xi = rule.points[q], t = 2.0 * xi - 1.0;
    double p0 = 1.0, p1 = t, d0 = 0.0, d1 = 1.0, e0 = 0.0, e1 = 0.0;  // P, P', P'' in t
    for (int k = 0; k < basis_size; ++k) {
      const double pk = k == 0 ? p0 : p1, dk = k == 0 ? d0 : d1, ek = k == 0 ? e0 : e1;
      value[k] = xi * xi * pk;
      // d/dξ = 2 d/dt: (ξ² P)'' = 2P + 8ξ P' + 4ξ² P''
      curvature[k] = 2.0 * pk + 8.0 * xi * dk + 4.0 * xi * xi * ek;
      if (k >= 1) {  // advance (P_{k−1}, P_k) → (P_k, P_{k+1})
        const double p2 = ((2 * k + 1) * t * p1 - k * p0) / (k + 1);
        const double d2 = d0 + (2 * k + 1) * p1, e2 = e0 + (2 * k + 1) * d1;
        p0 = p1, p1 = p2, d0 = d1, d1 = d2, e0 = e1, e1 = e2;
      }
    }
    const double w = rule.weights[q];
    mass += w * s.mass_at(xi) * value * value.transpose();
    stiffness += w * s.flatwise_stiffness_at(xi) * curvature * curvature.transpose();
  }
  const double length = p.length;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(stiffness, mass);
  return (solver.eigenvalues() / std::pow(length, 4)).cwiseSqrt();
}

TEST(SectionProperties, TaperedBeamConvergesToTheRitzReference) {
  Parameters p = testing::paper_parameters();
  p = with_table(p, tapered(p));
  // The polynomial Ritz converges by K = 12 to the rounding of its eigensolve (~1e-9 relative,
  // from the conditioning of its mass matrix; it wanders at that level for K = 12 … 30).
  const Eigen::VectorXd reference = ritz_reference(p, 14);
  const Eigen::VectorXd coarser = ritz_reference(p, 12);
  constexpr double kReferenceError = 3e-9;
  for (int i = 0; i < 3; ++i) ASSERT_NEAR(coarser[i], reference[i], kReferenceError * reference[i]);
  // A taper raises the first frequency above the uniform beam's (lighter tip).
  EXPECT_GT(reference[0], testing::analytic_cantilever_frequency(testing::paper_parameters(), 1));
  std::printf("tapered beam, Ritz reference: %.10f %.10f %.10f rad/s\n", reference[0], reference[1],
              reference[2]);
  // Finite differences: second order.
  std::array<Eigen::VectorXd, 3> errors;
  const std::array<int, 3> nodes = {21, 41, 81};
  for (int m = 0; m < 3; ++m) {
    const Eigen::VectorXd w =
        FiniteDifferenceBeam(p, testing::flat_plate(p), nodes[m]).natural_frequencies().head(3);
    errors[m] = ((w - reference.head(3)).array() / reference.head(3).array()).matrix();
  }
  for (int i = 0; i < 3; ++i) {
    const double order = testing::observed_order(errors[1][i], errors[2][i]);
    std::printf("FD mode %d: relative errors %.3e %.3e %.3e (N = 21, 41, 81), order %.3f\n", i + 1,
                errors[0][i], errors[1][i], errors[2][i], order);
    EXPECT_NEAR(order, 2.0, 0.1) << "mode " << i + 1;
  }
  // Assumed modes: the Ritz modes of n + 12 cantilever modes (D86).
  for (int n = 1; n <= 4; ++n) {
    const Eigen::VectorXd w = AssumedModesBeam(p, testing::flat_plate(p), n).natural_frequencies();
    std::printf("AM n = %d: relative errors", n);
    for (int i = 0; i < std::min(n, 3); ++i) {
      const double error = (w[i] - reference[i]) / reference[i];
      std::printf(" %.3e", error);
      EXPECT_GE(error, -kReferenceError) << "Ritz is an upper bound: mode " << i + 1;
      EXPECT_LT(error, 1e-6) << "n = " << n << ", mode " << i + 1;
    }
    std::printf("\n");
  }
}

// Damping (D87): the first fixed-hub mode has the damping ratio ζ exactly, and with the air off
// the energy falls at N_b μ ċᵀ K ċ, the discrete μ ∫ EI v̇''² dx.
TEST(StructuralDamping, FirstModeHasTheGivenDampingRatio) {
  for (bool fd : {true, false}) {
    Parameters p = testing::paper_parameters();
    p = with_table(p, tapered(p));
    p.damping_ratio = 0.03;
    const auto system = beam(p, fd, fd ? 21 : 4);
    const Eigen::MatrixXd& k = system->stiffness_matrix();
    const Eigen::VectorXd inverse_mass = system->beam_mass_diagonal().cwiseInverse();
    const int n = system->num_beam_coordinates();
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    a.topRightCorner(n, n).setIdentity();
    const Eigen::MatrixXd acceleration = inverse_mass.asDiagonal() * k;  // M⁻¹ K
    a.bottomLeftCorner(n, n) = -acceleration;
    a.bottomRightCorner(n, n) = -system->damping_factor() * acceleration;
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues();
    const double omega1 = system->natural_frequencies()[0];
    Eigen::Index first = 0;
    (lambda.array().abs() - omega1).abs().minCoeff(&first);
    EXPECT_NEAR(-lambda[first].real() / std::abs(lambda[first]), 0.03, 1e-10);
    // ω₁₀ of the damping factor and natural_frequencies() come from two eigenvalue solves of
    // the non-symmetric FD operator: equal to its conditioning (see above), not to the ulp.
    EXPECT_NEAR(system->damping_factor(), 2.0 * 0.03 / omega1, 1e-10 * system->damping_factor());
  }
}

double energy_rate(const Dynamics& system, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  // dE/dt = ∇E · f, by Richardson-extrapolated central differences along f.
  const auto workspace = system.make_workspace();
  Eigen::VectorXd f(x.size());
  system.derivative(x, u, f, *workspace);
  const auto central = [&](double h) {
    return (system.energy(x + h * f) - system.energy(x - h * f)) / (2.0 * h);
  };
  return (4.0 * central(5e-7) - central(1e-6)) / 3.0;
}

TEST(StructuralDamping, EnergyFallsAtTheRateOfTheDampingOperator) {
  for (bool fd : {true, false}) {
    Parameters p = testing::without_air(testing::paper_parameters());
    p.centrifugal_stiffening = true;
    p = with_table(p, tapered(p));
    Parameters damped = p;
    damped.damping_ratio = 0.05;
    const auto plain = beam(p, fd, fd ? 21 : 4), with = beam(damped, fd, fd ? 21 : 4);
    const Eigen::VectorXd x = testing::excited_state(*with);
    const Eigen::VectorXd u = Eigen::VectorXd::Zero(2);
    const int n = with->num_beam_coordinates();
    Eigen::VectorXd velocities(n);
    for (int k = 0; k < n; ++k) velocities[k] = x[state_index::beam_velocity(k)];
    const double rate =
        with->damping_factor() * velocities.dot(with->stiffness_matrix() * velocities);
    ASSERT_GT(rate, 0.0);
    const double difference = energy_rate(*with, x, u) - energy_rate(*plain, x, u);
    EXPECT_NEAR(difference, -rate, 1e-6 * rate) << (fd ? "FD" : "AM");
  }
}

// ċᵀ K ċ is the discrete ∫ EI v̇''² dx: for v̇ = s(x), the static-load shape (which meets the
// free end's conditions), the FD form converges to it, the modes' at once. The collocated FD
// form converges at first order only (measured 1.17 at N = 161 → 321): the tip row
// 2 δ²v_{N−1}/Δx⁴ is O(1/Δx²) where v'' vanishes, weighted by w_N Δx it leaves O(Δx) in cᵀKc;
// its frequencies still converge at second order (the test above).
TEST(StructuralDamping, DampingOperatorIsTheIntegralOfEIvDotSecondSquared) {
  Parameters p = testing::paper_parameters();
  p = with_table(p, tapered(p));
  const double length = p.length;
  const QuadratureRule rule = gauss_legendre(20, 0.0, length);
  double exact = 0.0;  // s'' = 4 (L − x)² / L⁴; EI linear: a degree-5 integrand
  for (Eigen::Index q = 0; q < rule.points.size(); ++q) {
    const double x = rule.points[q],
                 curvature = 4.0 * std::pow(length - x, 2) / std::pow(length, 4);
    exact +=
        rule.weights[q] * p.sections->flatwise_stiffness_at(x / length) * curvature * curvature;
  }
  std::array<double, 5> errors{};
  for (int m = 0; m < 5; ++m) {
    const FiniteDifferenceBeam fd(p, testing::flat_plate(p), 21 << m);
    const Eigen::VectorXd c =
        fd.coordinates_from_shape([&](double x) { return uniform_load_shape(x, length); });
    errors[m] = c.dot(fd.stiffness_matrix() * c) / exact - 1.0;
  }
  const double order = std::log(errors[3] / errors[4]) / std::log(2.0);
  std::printf("c'Kc against the integral of EI s''^2: %.3e %.3e %.3e %.3e %.3e, order %.2f\n",
              errors[0], errors[1], errors[2], errors[3], errors[4], order);
  for (int m = 1; m < 5; ++m) EXPECT_LT(std::abs(errors[m]), 0.5 * std::abs(errors[m - 1]));
  EXPECT_GT(order, 0.9);
  EXPECT_LT(std::abs(errors[4]), 2e-4);
  const AssumedModesBeam am(p, testing::flat_plate(p), 6);
  const Eigen::VectorXd eta =
      am.coordinates_from_shape([&](double x) { return uniform_load_shape(x, length); });
  EXPECT_NEAR(eta.dot(am.stiffness_matrix() * eta) / exact, 1.0, 1e-3);
}

TEST(StructuralDamping, JacobianMatchesCentralDifferences) {
  for (bool fd : {true, false}) {
    Parameters p;
    p = with_table(p, tapered(p));
    p.damping_ratio = 0.02;
    const auto system = beam(p, fd, fd ? 11 : 3);
    const Eigen::VectorXd x = testing::excited_state(*system);
    testing::expect_jacobian_matches_differences(*system, x, Eigen::Vector2d(0.2, 0.3), 1e-3);
  }
}

// (D87a): at RK4's step bound every eigenvalue λ of the damped system at rest (free hub, air off)
// has |R(λ Δt)| ≤ 1, R the RK4 polynomial; at twice the bound the damping's fast real roots are
// outside (without the scaling of (D87a) the undamped bound would be far outside).
TEST(StructuralDamping, RungeKutta4StepBoundKeepsTheDampedEigenvaluesStable) {
  for (bool fd : {true, false}) {
    Parameters p = testing::without_air(testing::paper_parameters());
    p = with_table(p, tapered(p));
    p.damping_ratio = 0.05;
    const auto system = beam(p, fd, fd ? 21 : 8);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(system->num_states());
    Eigen::MatrixXd a(x.size(), x.size());
    system->state_jacobian(x, Eigen::Vector2d::Zero(), a, *system->make_workspace());
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues();
    const double step = testing::rk4_max_stable_step(*system);
    const auto amplification = [&](double h) {
      double largest = 0.0;
      for (const std::complex<double> l : lambda) {
        const std::complex<double> z = l * h;
        largest = std::max(
            largest, std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0));
      }
      return largest;
    };
    EXPECT_LE(amplification(step), 1.0 + 1e-9) << (fd ? "FD" : "AM");
    EXPECT_GT(amplification(2.0 * step), 1.0) << (fd ? "FD" : "AM");
  }
}

}  // namespace
}  // namespace rotorbeam
