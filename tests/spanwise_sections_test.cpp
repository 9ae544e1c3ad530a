// A blade element with chord, twist and polars along the span (spanwise_sections.hpp,
// docs/model.md (D105)–(D107)): sections that describe the uniform blade give its loads and
// partials to round-off for every inflow; a tapered, twisted blade in hover without inflow
// gives the thrust and torque of the polynomial integrals; BEMT balances each annulus with
// the local solidity; the polars blend linearly in span; the partials match central
// differences; the grid's vectorized loops match the one-station code; bad sections are
// refused by name.

#include "rotorbeam/aero/spanwise_sections.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "rotorbeam/aero/aerodynamics_factory.hpp"
#include "rotorbeam/aero/blade_element.hpp"
#include "rotorbeam/aero/polar.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/discretization.hpp"

namespace rotorbeam {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kDensity = 1.2;  // ρ_f [kg/m³]
constexpr double kChord = 0.025;  // [m]
constexpr double kPitch = 8.0 * kDegree;
constexpr double kHubRadius = 0.1;  // [m]
constexpr double kLength = 1.0;     // [m]
constexpr int kSize = 21;           // the FD N = 21 load grid

std::shared_ptr<const Polar> linear_polar() {
  return std::make_shared<LinearPolar>(5.73, -1.0 * kDegree, 0.01, 0.002, 1.0);
}

std::unique_ptr<AerodynamicModel> make(const BladeElementOptions& options,
                                       std::shared_ptr<const Polar> polar = linear_polar()) {
  const AeroRotor rotor{kDensity, kChord, kPitch, kHubRadius, kLength};
  return make_aerodynamic_model(AerodynamicsKind::blade_element, rotor, options, std::move(polar));
}

// The FD grid x_g = L g/(N − 1) with trapezoidal weights, and section speeds of a rotor at
// Ω [rad/s] climbing at V [m/s] with a flapping beam (phase t [s]), docs/model.md (D3).
struct Grid {
  Eigen::VectorXd x, weights, tangential, vertical;
};
Grid grid_at(double spin, double climb, double t) {
  Grid grid{Eigen::VectorXd(kSize), Eigen::VectorXd::Constant(kSize, kLength / (kSize - 1)),
            Eigen::VectorXd(kSize), Eigen::VectorXd(kSize)};
  grid.weights[0] = grid.weights[kSize - 1] = 0.5 * kLength / (kSize - 1);
  for (int g = 0; g < kSize; ++g) {
    const double x = kLength * g / (kSize - 1);
    const double flap = 0.3 * (x / kLength) * std::sin(40.0 * t + 3.0 * x);  // v̇ [m/s]
    grid.x[g] = x;
    grid.tangential[g] = (kHubRadius + x) * spin - flap * std::sin(kPitch);
    grid.vertical[g] = climb + flap * std::cos(kPitch);
  }
  return grid;
}

double relative_gap(double a, double b, double scale) { return std::abs(a - b) / scale; }

// Sections sampling the uniform blade: constant chord, twist linear from 0 to `twist`.
SpanwiseSections uniform_sections(const std::vector<double>& fractions, double twist) {
  SpanwiseSections s;
  s.span_fraction = fractions;
  for (const double f : fractions) {
    s.chord.push_back(kChord);
    s.twist.push_back(twist * f);
  }
  return s;
}

struct Variant {
  InflowKind inflow;
  bool tip_loss, root_loss;
};

// For every inflow kind, tip and root loss on and off, sections with 2 and 4 stations that
// describe the uniform blade give the uniform model's loads, uniform inflow and partials along
// a trajectory of warm-started evaluations to round-off (the twist sampled as w·twist instead
// of twist·x/L: an ulp).
TEST(SpanwiseSections, ConstantChordAndLinearTwistReproduceTheUniformBlade) {
  const double twist = -8.0 * kDegree;
  const Variant variants[] = {{InflowKind::none, false, false}, {InflowKind::uniform, false, false},
                              {InflowKind::bem, true, false},   {InflowKind::bem, false, false},
                              {InflowKind::bem, true, true},    {InflowKind::bem, false, true}};
  for (const Variant& v : variants) {
    for (const auto& fractions : {std::vector<double>{0.0, 1.0}, {0.0, 0.3, 0.55, 1.0}}) {
      SCOPED_TRACE(std::string(to_string(v.inflow)) + ", tip loss " + std::to_string(v.tip_loss) +
                   ", root loss " + std::to_string(v.root_loss) + ", " +
                   std::to_string(fractions.size()) + " stations");
      BladeElementOptions uniform;
      uniform.inflow = v.inflow;
      uniform.num_blades = 3;
      uniform.tip_loss = v.tip_loss;
      uniform.root_loss = v.root_loss;
      uniform.twist = twist;
      BladeElementOptions tabled = uniform;
      tabled.twist = 0.0;
      tabled.sections = uniform_sections(fractions, twist);
      const auto a = make(uniform), b = make(tabled);
      const auto wa = a->make_workspace(kSize), wb = b->make_workspace(kSize);
      std::vector<SectionLoads> la(kSize), lb(kSize);
      std::vector<SectionLoadDerivatives> da(kSize), db(kSize);
      for (int k = 0; k < 12; ++k) {
        const double t = 75e-6 * k;
        const Grid grid = grid_at(80.0 * (1.0 + 0.05 * t), 0.2 + 0.5 * t, t);
        const GridSpeeds speeds{grid.x, grid.weights, grid.tangential, grid.vertical,
                                0.2 + 0.5 * t};
        const UniformInflow ia = a->grid_loads(speeds, *wa, la);
        const UniformInflow ib = b->grid_loads(speeds, *wb, lb);
        EXPECT_NEAR(ia.induced_velocity, ib.induced_velocity, 1e-12);
        EXPECT_LE(relative_gap(ia.thrust, ib.thrust, std::abs(ia.thrust) + 1e-300), 1e-12);
        a->grid_load_derivatives(speeds, ia.induced_velocity, *wa, da);
        b->grid_load_derivatives(speeds, ib.induced_velocity, *wb, db);
        double scale = 0.0, rate = 0.0;
        for (int g = 0; g < kSize; ++g) {
          scale = std::max({scale, std::abs(la[g].lift), std::abs(la[g].drag)});
          rate = std::max({rate, std::abs(da[g].by_tangential_speed.lift),
                           std::abs(da[g].by_vertical_speed.lift)});
        }
        ASSERT_GT(scale, 0.0);
        for (int g = 0; g < kSize; ++g) {
          EXPECT_LE(relative_gap(la[g].lift, lb[g].lift, scale), 1e-11) << "station " << g;
          EXPECT_LE(relative_gap(la[g].drag, lb[g].drag, scale), 1e-11) << "station " << g;
          EXPECT_LE(relative_gap(la[g].normal, lb[g].normal, scale), 1e-11) << "station " << g;
          const SectionLoads* pa[] = {&da[g].by_tangential_speed, &da[g].by_vertical_speed};
          const SectionLoads* pb[] = {&db[g].by_tangential_speed, &db[g].by_vertical_speed};
          for (int j = 0; j < 2; ++j) {
            EXPECT_LE(relative_gap(pa[j]->lift, pb[j]->lift, rate), 1e-10) << "station " << g;
            EXPECT_LE(relative_gap(pa[j]->drag, pb[j]->drag, rate), 1e-10) << "station " << g;
            EXPECT_LE(relative_gap(pa[j]->normal, pb[j]->normal, rate), 1e-10) << "station " << g;
          }
        }
      }
    }
  }
}

// Polynomials in x [m] as coefficient vectors (p[i] x^i), for the closed forms.
using Poly = std::vector<double>;
Poly operator*(const Poly& p, const Poly& q) {
  Poly r(p.size() + q.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
  }
  return r;
}
Poly operator+(const Poly& p, const Poly& q) {
  Poly r(std::max(p.size(), q.size()), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) r[i] += p[i];
  for (std::size_t i = 0; i < q.size(); ++i) r[i] += q[i];
  return r;
}
double integral(const Poly& p, double a, double b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double n = static_cast<double>(i + 1);
    sum += p[i] * (std::pow(b, n) - std::pow(a, n)) / n;
  }
  return sum;
}
// The line through (a, fa) and (b, fb).
Poly line(double a, double fa, double b, double fb) {
  const double slope = (fb - fa) / (b - a);
  return {fa - slope * a, slope};
}

// Hover without inflow (U_p = 0, U_t = Ω(r + x)): φ = 0 and α_e = α + α_tw(x), so with the
// linear polar C_L = a(α_e − α_0), C_D = c_d0 + c_d1 α_e + c_d2 α_e² and the chord and twist
// linear between stations, the thrust per blade ∫ ½ρ c Ω²(r+x)² C_L dx and the torque
// ∫ ½ρ c Ω²(r+x)³ C_D dx are integrals of polynomials (degree ≤ 4 and 6 per interval), done
// here in closed form. The model's loads summed with Gauss–Legendre weights (4 points per
// interval: exact for degree 7) give them to round-off.
TEST(SpanwiseSections, TaperedTwistedBladeInHoverHasTheClosedFormThrustAndTorque) {
  const double a = 5.73, alpha0 = -1.0 * kDegree, cd0 = 0.01, cd1 = 0.002, cd2 = 1.0;
  const double spin = 80.0;  // Ω [rad/s]
  SpanwiseSections s;
  s.span_fraction = {0.0, 0.25, 0.7, 1.0};
  s.chord = {0.04, 0.035, 0.022, 0.012};
  s.twist = {6.0 * kDegree, 3.0 * kDegree, -1.0 * kDegree, -4.0 * kDegree};
  BladeElementOptions options;
  options.inflow = InflowKind::none;
  options.sections = s;
  const auto model = make(options, std::make_shared<LinearPolar>(a, alpha0, cd0, cd1, cd2));
  const double gauss_x[] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                            0.8611363115940526};
  const double gauss_w[] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                            0.3478548451374538};
  double thrust = 0.0, torque = 0.0, thrust_exact = 0.0, torque_exact = 0.0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    const double x0 = s.span_fraction[k] * kLength, x1 = s.span_fraction[k + 1] * kLength;
    const Poly chord = line(x0, s.chord[k], x1, s.chord[k + 1]);
    const Poly alpha = line(x0, kPitch + s.twist[k], x1, kPitch + s.twist[k + 1]);
    const Poly lift = (alpha + Poly{-alpha0}) * Poly{a};
    const Poly drag = Poly{cd0} + alpha * Poly{cd1} + alpha * alpha * Poly{cd2};
    const Poly speed2 = Poly{kHubRadius * spin, spin} * Poly{kHubRadius * spin, spin};
    const Poly arm = {kHubRadius, 1.0};
    thrust_exact += integral(Poly{0.5 * kDensity} * chord * speed2 * lift, x0, x1);
    torque_exact += integral(Poly{0.5 * kDensity} * chord * speed2 * drag * arm, x0, x1);
    for (int i = 0; i < 4; ++i) {
      const double x = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * gauss_x[i];
      const double w = 0.5 * (x1 - x0) * gauss_w[i];
      const SectionLoads l = model->loads(x, spin * (kHubRadius + x), 0.0);
      thrust += w * l.lift;
      torque += w * (kHubRadius + x) * l.drag;
    }
  }
  EXPECT_GT(thrust_exact, 0.0);
  EXPECT_NEAR(thrust, thrust_exact, 1e-12 * thrust_exact);
  EXPECT_NEAR(torque, torque_exact, 1e-12 * torque_exact);
  // The root's chord everywhere would be another rotor: the taper is seen.
  BladeElementOptions root_chord = options;
  for (double& c : root_chord.sections.chord) c = s.chord.front();
  const auto wide = make(root_chord, std::make_shared<LinearPolar>(a, alpha0, cd0, cd1, cd2));
  EXPECT_GT(wide->loads(0.9, spin * (kHubRadius + 0.9), 0.0).lift,
            1.5 * model->loads(0.9, spin * (kHubRadius + 0.9), 0.0).lift);
}

// Hover with BEMT on a tapered, twisted blade of 3 blades with tip and root loss: at every
// station the state's loads are the blade element's (D65)–(D66) with the test's own chord
// c(x) at the state's φ, and the annulus balances momentum with them, N_b f_z =
// 4π ρ F (V_c + v_i) v_i (r + x) (D68): the local solidity N_b c(x)/(2π r).
TEST(SpanwiseSections, BemtBalancesEachAnnulusWithTheLocalChord) {
  SpanwiseSections s;
  s.span_fraction = {0.0, 0.4, 1.0};
  s.chord = {0.06, 0.04, 0.015};
  s.twist = {8.0 * kDegree, 2.0 * kDegree, -5.0 * kDegree};
  BladeElementOptions options;
  options.inflow = InflowKind::bem;
  options.num_blades = 3;
  options.root_loss = true;
  options.sections = s;
  const auto polar = linear_polar();
  const auto model = make(options, polar);
  const auto& blade = dynamic_cast<const BladeElementAerodynamics&>(*model);
  for (const double climb : {0.0, 1.5}) {
    for (const double x : {0.05, 0.2, 0.4, 0.63, 0.9, 0.97}) {
      SCOPED_TRACE("V_c = " + std::to_string(climb) + " m/s, x = " + std::to_string(x) + " m");
      const double radius = kHubRadius + x, tangential = 80.0 * radius;
      const auto st = blade.station(x, tangential, climb);
      const std::size_t k = x < 0.4 ? 0 : 1;
      const double w =
          (x / kLength - s.span_fraction[k]) / (s.span_fraction[k + 1] - s.span_fraction[k]);
      const double chord = s.chord[k] + w * (s.chord[k + 1] - s.chord[k]);
      const double pitch = kPitch + s.twist[k] + w * (s.twist[k + 1] - s.twist[k]);
      EXPECT_NEAR(blade.section_chord(x), chord, 1e-15);
      EXPECT_NEAR(st.angle_of_attack, pitch - st.inflow_angle, 1e-14);
      const double wind = climb + st.induced_velocity;
      const double speed2 = tangential * tangential + wind * wind;
      const PolarCoefficients c = polar->coefficients(st.angle_of_attack);
      const double phi = std::atan2(wind, tangential);
      const double thrust =
          0.5 * kDensity * chord * speed2 * (c.lift * std::cos(phi) - c.drag * std::sin(phi));
      EXPECT_NEAR(st.loads.lift, thrust, 1e-11 * std::abs(thrust));
      const double momentum =
          4.0 * std::numbers::pi * kDensity * st.loss_factor * wind * st.induced_velocity * radius;
      EXPECT_GT(st.induced_velocity, 0.0);
      EXPECT_NEAR(3.0 * st.loads.lift, momentum, 1e-9 * std::abs(momentum));
    }
  }
}

// Polars per station blended in span (D106): at a station its own polar, halfway between two
// stations the average of theirs at the section's angle of attack; with no inflow the loads
// are then the average of the two polars' loads (linear in C_L, C_D at a fixed φ).
TEST(SpanwiseSections, PolarsBlendLinearlyInSpan) {
  const auto inner = std::make_shared<LinearPolar>(6.0, -2.0 * kDegree, 0.008, 0.0, 0.8);
  const auto outer = std::make_shared<TablePolar>(
      std::vector<double>{-20.0 * kDegree, 0.0, 20.0 * kDegree},
      std::vector<double>{-1.4, 0.1, 1.6}, std::vector<double>{0.05, 0.01, 0.07});
  SpanwiseSections s = uniform_sections({0.0, 0.5, 1.0}, 0.0);
  s.polars = {inner, outer, nullptr};  // the tip: the rotor's polar
  for (const InflowKind inflow : kInflowKinds) {
    SCOPED_TRACE(to_string(inflow));
    BladeElementOptions options;
    options.inflow = inflow;
    options.sections = s;
    const auto rotor_polar = linear_polar();
    const auto model = make(options, rotor_polar);
    const auto& blade = dynamic_cast<const BladeElementAerodynamics&>(*model);
    // x/L, the inner and outer polar there and the outer one's weight w.
    const double x_at[] = {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
    const Polar* left[] = {inner.get(), inner.get(), inner.get(),      outer.get(),
                           outer.get(), outer.get(), rotor_polar.get()};
    const Polar* right[] = {inner.get(),       outer.get(),       outer.get(),      outer.get(),
                            rotor_polar.get(), rotor_polar.get(), rotor_polar.get()};
    const double weight[] = {0.5, 0.2, 0.5, 0.5, 0.5, 0.8, 0.5};
    for (int i = 0; i < 7; ++i) {
      const double x = x_at[i] * kLength;
      const auto st = blade.station(x, 80.0 * (kHubRadius + x) + 1.0, 0.3);
      const PolarCoefficients a = left[i]->coefficients(st.angle_of_attack);
      const PolarCoefficients b = right[i]->coefficients(st.angle_of_attack);
      const double w = weight[i];
      EXPECT_NEAR(st.lift_coefficient, (1.0 - w) * a.lift + w * b.lift, 1e-14) << "x = " << x;
      EXPECT_NEAR(st.drag_coefficient, (1.0 - w) * a.drag + w * b.drag, 1e-14) << "x = " << x;
    }
  }
  // No inflow, halfway: the loads are the average of the neighbouring polars' loads.
  BladeElementOptions options;
  options.inflow = InflowKind::none;
  options.sections = s;
  const auto blended = make(options);
  options.sections.polars.clear();
  const auto with_inner = make(options, inner), with_outer = make(options, outer);
  const double x = 0.25, tangential = 80.0 * (kHubRadius + x), vertical = 0.7;
  const SectionLoads m = blended->loads(x, tangential, vertical);
  const SectionLoads p = with_inner->loads(x, tangential, vertical);
  const SectionLoads q = with_outer->loads(x, tangential, vertical);
  EXPECT_NEAR(m.lift, 0.5 * (p.lift + q.lift), 1e-12 * std::abs(m.lift));
  EXPECT_NEAR(m.drag, 0.5 * (p.drag + q.drag), 1e-12 * std::abs(m.drag));
  EXPECT_NEAR(m.normal, 0.5 * (p.normal + q.normal), 1e-12 * std::abs(m.normal));
}

// The loads' partials by U_t and U_p (the BEMT's with the implicit derivative of its inflow,
// (D72)) of a tapered, twisted blade with smooth polars blended per station, and without them
// (the vectorized loops), against central differences of the loads; the grid's partials are
// the one-station ones.
TEST(SpanwiseSections, LoadDerivativesMatchCentralDifferences) {
  SpanwiseSections s;
  s.span_fraction = {0.0, 0.35, 1.0};
  s.chord = {0.05, 0.03, 0.015};
  s.twist = {5.0 * kDegree, 1.0 * kDegree, -6.0 * kDegree};
  for (const bool per_station : {false, true}) {
    if (per_station) {
      s.polars = {std::make_shared<LinearPolar>(6.0, -2.0 * kDegree, 0.008, 0.0, 0.8), nullptr,
                  std::make_shared<LinearPolar>(5.2, 0.0, 0.012, 0.001, 1.2)};
    }
    for (const InflowKind inflow : kInflowKinds) {
      SCOPED_TRACE(std::string(to_string(inflow)) + (per_station ? ", polars per station" : ""));
      BladeElementOptions options;
      options.inflow = inflow;
      options.num_blades = 2;
      options.sections = s;
      const auto model = make(options);
      const Grid grid = grid_at(80.0, 0.4, 0.01);
      const auto workspace = model->make_workspace(kSize);
      std::vector<SectionLoads> loads(kSize);
      std::vector<SectionLoadDerivatives> grid_partials(kSize);
      const GridSpeeds speeds{grid.x, grid.weights, grid.tangential, grid.vertical, 0.4};
      const double induced = model->grid_loads(speeds, *workspace, loads).induced_velocity;
      model->grid_load_derivatives(speeds, induced, *workspace, grid_partials);
      for (int g = 1; g < kSize; g += 3) {
        const double x = grid.x[g], u = grid.tangential[g], p = grid.vertical[g] + induced;
        const SectionLoadDerivatives d = model->load_derivatives(x, u, p);
        const double h = 1e-5 * u;
        const SectionLoads tp = model->loads(x, u + h, p), tm = model->loads(x, u - h, p);
        const SectionLoads pp = model->loads(x, u, p + h), pm = model->loads(x, u, p - h);
        const double scale =
            std::abs(d.by_tangential_speed.lift) + std::abs(d.by_vertical_speed.lift);
        const auto near = [&](double analytic, double plus, double minus, const char* what) {
          EXPECT_NEAR(analytic, (plus - minus) / (2.0 * h), 1e-6 * scale)
              << what << " at x = " << x;
        };
        near(d.by_tangential_speed.lift, tp.lift, tm.lift, "dℓ/dU_t");
        near(d.by_tangential_speed.drag, tp.drag, tm.drag, "dd/dU_t");
        near(d.by_tangential_speed.normal, tp.normal, tm.normal, "df_n/dU_t");
        near(d.by_vertical_speed.lift, pp.lift, pm.lift, "dℓ/dU_p");
        near(d.by_vertical_speed.drag, pp.drag, pm.drag, "dd/dU_p");
        near(d.by_vertical_speed.normal, pp.normal, pm.normal, "df_n/dU_p");
        EXPECT_NEAR(grid_partials[g].by_tangential_speed.lift, d.by_tangential_speed.lift,
                    1e-9 * scale);
        EXPECT_NEAR(grid_partials[g].by_vertical_speed.drag, d.by_vertical_speed.drag,
                    1e-9 * scale);
      }
    }
  }
}

// The grid's loops (per-station chord and pitch in the vectorized chunks, bemt_batch.cpp),
// sampled per pass (loads_on_grid) and kept in the workspace (grid_loads, sampled again when
// the grid changes), against the one-station code on a tapered, twisted blade, along
// warm-started evaluations.
TEST(SpanwiseSections, GridLoadsEqualTheOneStationLoads) {
  SpanwiseSections s;
  s.span_fraction = {0.0, 0.2, 0.5, 0.8, 1.0};
  s.chord = {0.05, 0.045, 0.03, 0.02, 0.012};
  s.twist = {9.0 * kDegree, 5.0 * kDegree, 0.0, -3.0 * kDegree, -4.0 * kDegree};
  for (const InflowKind inflow : {InflowKind::none, InflowKind::bem}) {
    SCOPED_TRACE(to_string(inflow));
    BladeElementOptions options;
    options.inflow = inflow;
    options.num_blades = 3;
    options.sections = s;
    const auto model = make(options);
    const auto& blade = dynamic_cast<const BladeElementAerodynamics&>(*model);
    std::vector<InflowStart> grid_starts(kSize), station_starts(kSize);
    std::vector<SectionLoads> loads(kSize), kept_loads(kSize);
    const auto workspace = model->make_workspace(kSize);  // keeps the sections sampled
    for (int k = 0; k < 20; ++k) {
      const double t = 75e-6 * k;
      Grid grid = grid_at(80.0 * (1.0 + 0.02 * t), 0.3, t);
      if (k >= 10) grid.x *= 0.97;  // another grid: the workspace samples again
      blade.loads_on_grid(grid.x, grid.tangential, grid.vertical, 0.0, grid_starts, loads);
      model->grid_loads({grid.x, grid.weights, grid.tangential, grid.vertical, 0.3}, *workspace,
                        kept_loads);
      for (int g = 0; g < kSize; ++g) {
        const SectionLoads e =
            blade.station_loads(grid.x[g], grid.tangential[g], grid.vertical[g], station_starts[g]);
        const double scale = std::abs(e.lift) + std::abs(e.drag);
        EXPECT_NEAR(loads[g].lift, e.lift, 1e-10 * scale) << "station " << g;
        EXPECT_NEAR(loads[g].drag, e.drag, 1e-10 * scale) << "station " << g;
        EXPECT_NEAR(kept_loads[g].lift, e.lift, 1e-10 * scale) << "station " << g << ", " << k;
        EXPECT_NEAR(kept_loads[g].drag, e.drag, 1e-10 * scale) << "station " << g << ", " << k;
      }
    }
  }
}

// The sections reach the beam through DiscretizationOptions::blade_element (the configuration
// fills it): for both discretizations and every inflow, a uniform table gives the uniform
// blade's x → ẋ to round-off, and a blade of twice the chord at the tip another one.
TEST(SpanwiseSections, ReachTheBeamThroughTheDiscretizationOptions) {
  const Parameters p;
  for (const DiscretizationMethod method :
       {DiscretizationMethod::finite_difference, DiscretizationMethod::assumed_modes}) {
    for (const InflowKind inflow : kInflowKinds) {
      SCOPED_TRACE(std::string(to_string(inflow)) +
                   (method == DiscretizationMethod::assumed_modes ? ", AM" : ", FD"));
      DiscretizationOptions o;
      o.method = method;
      o.nodes = 21;
      o.modes = 2;
      o.blade_element.inflow = inflow;
      const auto uniform = make_discretization(p, o);
      o.blade_element.sections.span_fraction = {0.0, 0.5, 1.0};
      o.blade_element.sections.chord.assign(3, p.chord);
      o.blade_element.sections.twist.assign(3, 0.0);
      const auto tabled = make_discretization(p, o);
      o.blade_element.sections.chord = {p.chord, p.chord, 2.0 * p.chord};
      const auto tapered = make_discretization(p, o);
      Eigen::VectorXd x = initial_state(*uniform, InitialConditions{});
      x[state_index::kAngularVelocity] = 80.0;
      x[state_index::kClimbRate] = 0.2;
      const Eigen::Vector2d u(0.0, 0.7);
      Eigen::VectorXd a(x.size()), b(x.size()), c(x.size());
      uniform->derivative(x, u, a, *uniform->make_workspace());
      tabled->derivative(x, u, b, *tabled->make_workspace());
      tapered->derivative(x, u, c, *tapered->make_workspace());
      EXPECT_LE((a - b).norm(), 1e-11 * a.norm());
      // More chord outboard: other loads, another motion (the sections are not ignored).
      EXPECT_GT((a - c).norm(), 1e-3 * a.norm());
    }
  }
}

std::string message_of(const BladeElementOptions& options,
                       AerodynamicsKind kind = AerodynamicsKind::blade_element) {
  try {
    const AeroRotor rotor{kDensity, kChord, kPitch, kHubRadius, kLength};
    make_aerodynamic_model(kind, rotor, options, linear_polar());
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(SpanwiseSections, RefuseBadSectionsNamingWhat) {
  const SpanwiseSections good = uniform_sections({0.0, 0.5, 1.0}, 0.0);
  const auto refused = [&](auto change, const std::string& expected) {
    BladeElementOptions options;
    options.sections = good;
    change(options);
    const std::string message = message_of(options);
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  refused(
      [](auto& o) {
        o.sections.span_fraction = {0.0, 0.6, 0.5};
      },
      "station 3 of 3: span_fraction");
  refused([](auto& o) { o.sections.span_fraction = {0.0, 0.5, 0.5}; }, "does not increase");
  refused(
      [](auto& o) {
        o.sections.span_fraction = {0.1, 0.5, 1.0};
      },
      "first span_fraction is 0.1");
  refused([](auto& o) { o.sections.span_fraction = {0.0, 0.5, 0.9}; }, "last span_fraction is 0.9");
  refused([&](auto& o) { o.sections.span_fraction[1] = nan; }, "span_fraction = nan");
  refused([](auto& o) { o.sections.chord[1] = 0.0; }, "station 2 of 3: chord = 0 m");
  refused([](auto& o) { o.sections.chord[2] = -0.01; }, "chord = -0.01 m");
  refused([&](auto& o) { o.sections.chord[0] = nan; }, "station 1 of 3: chord = nan");
  refused([&](auto& o) { o.sections.twist[2] = nan; }, "station 3 of 3: twist = nan");
  refused([](auto& o) { o.sections.chord.pop_back(); }, "chord has 2 entries, span_fraction 3");
  refused([](auto& o) { o.sections.twist.push_back(0.0); }, "twist has 4 entries");
  refused([](auto& o) { o.sections.polars = {nullptr}; }, "polars has 1 entries");
  refused([](auto& o) { o.sections = uniform_sections({0.0}, 0.0); }, "at least 2");
  refused([](auto& o) { o.sections.twist[1] = 85.0 * kDegree; }, "station 2 (span fraction 0.5)");
  refused([](auto& o) { o.twist = 0.1; }, "their twist replaces it");
  BladeElementOptions options;
  options.sections = good;
  EXPECT_NE(message_of(options, AerodynamicsKind::flat_plate).find("blade-element"),
            std::string::npos);
  EXPECT_EQ(message_of(options), "(accepted)");
  EXPECT_NO_THROW(validate(good));
}

}  // namespace
}  // namespace rotorbeam
