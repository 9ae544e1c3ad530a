#include "rotorbeam/aero/blade_element.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "aero/bemt_acceptance.hpp"
#include "aero/blade_element_detail.hpp"
#include "common/format.hpp"
#include "rotorbeam/aero/bemt.hpp"
#include "rotorbeam/aero/momentum_inflow.hpp"
#include "rotorbeam/aero/root_finding.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

namespace {
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
using blade_element_detail::kBemtTolerance;
using blade_element_detail::kTipOffset;
using blade_element_detail::rethrow_at_station;
}  // namespace

void blade_element_detail::rethrow_at_station(const RunError& error, double x, double radius) {
  throw RunError("blade element at x = " + format_number(x) + " m (" + format_number(radius) +
                 " m from the axis): " + error.what());
}

BladeElementAerodynamics::BladeElementAerodynamics(double air_density, double chord, double pitch,
                                                   double hub_radius, double length,
                                                   std::shared_ptr<const Polar> polar,
                                                   const BladeElementOptions& options)
    : air_density_(air_density),
      chord_(chord),
      pitch_(pitch),
      sin_pitch_(std::sin(pitch)),
      cos_pitch_(std::cos(pitch)),
      hub_radius_(hub_radius),
      length_(length),
      polar_(std::move(polar)),
      options_(options) {
  if (!polar_) polar_ = std::make_shared<FlatPlatePolar>();
  linear_polar_ = dynamic_cast<const LinearPolar*>(polar_.get());
  if (options_.num_blades < 1) {
    throw InputError("rotor.blades = " + std::to_string(options_.num_blades) +
                     ": a rotor needs at least 1 blade");
  }
  const double tip_pitch = pitch_ + options_.twist;
  if (!std::isfinite(options_.twist) || std::abs(tip_pitch) >= 0.5 * std::numbers::pi) {
    throw InputError(
        "rotor.twist_deg = " + format_number(options_.twist * kDegreesPerRadian) +
        ": the tip's pitch α + twist = " + format_number(tip_pitch * kDegreesPerRadian) +
        " deg must lie strictly between -90 and 90 deg");
  }
  if (options_.inflow != InflowKind::none && !(air_density_ > 0.0)) {
    throw InputError("environment.air_density = " + format_number(air_density_) +
                     ": aerodynamics.inflow = \"" + to_string(options_.inflow) +
                     "\" needs air (momentum theory divides by ρ_f); use inflow = \"none\"");
  }
  if (options_.inflow == InflowKind::bem && options_.root_loss && !(hub_radius_ > 0.0)) {
    throw InputError("aerodynamics.root_loss = true needs hub.radius > 0 (the root radius)");
  }
  const SpanwiseSections& sections = options_.sections;
  if (!sections.empty()) {
    validate(sections, "blade sections");
    if (options_.twist != 0.0) {
      throw InputError("rotor.twist_deg = " + format_number(options_.twist * kDegreesPerRadian) +
                       " with blade sections along the span: their twist replaces it (set 0)");
    }
    // The pitch is linear between stations: its extremes are at stations.
    for (std::size_t k = 0; k < sections.size(); ++k) {
      const double pitch = pitch_ + sections.twist[k];
      if (std::abs(pitch) >= 0.5 * std::numbers::pi) {
        throw InputError("blade sections: station " + std::to_string(k + 1) + " (span fraction " +
                         format_number(sections.span_fraction[k]) +
                         "): its pitch α + twist = " + format_number(pitch * kDegreesPerRadian) +
                         " deg must lie strictly between -90 and 90 deg");
      }
    }
    for (const std::shared_ptr<const Polar>& polar : sections.polars) {
      station_polars_.push_back(polar ? polar.get() : polar_.get());
    }
  }
  grid_vectorized_ = linear_polar_ != nullptr && !options_.zero_inflow_angle &&
                     !(options_.inflow == InflowKind::bem && options_.root_loss) &&
                     station_polars_.empty();
}

// (D105)–(D106): s = x/L in [s_k, s_k+1], w = (s − s_k)/(s_k+1 − s_k); c and α_tw linear in
// w, the polars blended with w (a station's own polar at w = 0 or 1).
BladeElementAerodynamics::SectionGeometry BladeElementAerodynamics::interpolated_section(
    double x) const {
  const SpanwiseSections& s = options_.sections;
  const std::vector<double>& f = s.span_fraction;
  const double span = std::clamp(x / length_, 0.0, 1.0);  // NaN stays NaN
  // The interval k with f[k] ≤ span < f[k+1] (the last one for the tip).
  const auto above = std::upper_bound(f.begin() + 1, f.end() - 1, span);
  const auto k = static_cast<std::size_t>(above - f.begin()) - 1;
  const double w = (span - f[k]) / (f[k + 1] - f[k]);
  SectionGeometry g{s.chord[k] + w * (s.chord[k + 1] - s.chord[k]),
                    pitch_ + (s.twist[k] + w * (s.twist[k + 1] - s.twist[k])), polar_.get(),
                    BlendedPolar(*polar_, *polar_, 0.0)};
  if (!station_polars_.empty()) {
    const Polar* inner = station_polars_[k];
    const Polar* outer = station_polars_[k + 1];
    if (w == 0.0 || inner == outer) {
      g.single = inner;
    } else if (w == 1.0) {
      g.single = outer;
    } else {
      g.single = nullptr;
      g.blend = BlendedPolar(*inner, *outer, w);
    }
  }
  return g;
}

double BladeElementAerodynamics::disc_area() const {
  return std::numbers::pi * rotor_radius() * rotor_radius();
}

// docs/model.md (D65)–(D66) with cos φ = U_t/W, sin φ = (U_p + v_i)/W, so that
//   f_z = ½ρc W (C_L U_t − C_D w),   f_t = ½ρc W (C_L w + C_D U_t),   w = U_p + v_i.
SectionLoads BladeElementAerodynamics::element(const SectionGeometry& g, double tangential,
                                               double wind, SectionLoadDerivatives* derivatives,
                                               StationState* state) const {
  const double k = 0.5 * air_density_ * g.chord;
  const double pitch = g.pitch;
  const Polar& polar = g.polar();
  // W [m/s]: √ instead of hypot (one ulp apart), hypot where the squares could under- or
  // overflow.
  double speed = std::sqrt(tangential * tangential + wind * wind);
  if (!(speed > 1e-150 && speed < 1e150)) speed = std::hypot(tangential, wind);
  SectionLoads loads;
  if (options_.zero_inflow_angle) {
    // φ = 0: f_z = ½ρcW² C_L(θ), f_t = ½ρcW² C_D(θ), as the paper's (D15).
    const PolarCoefficients c = polar.coefficients(pitch);
    const double q = k * (tangential * tangential + wind * wind);
    loads.lift = q * c.lift;
    loads.drag = q * c.drag;
    loads.normal = loads.lift * cos_pitch_ + loads.drag * sin_pitch_;
    if (derivatives) {
      const double by_t = 2.0 * k * tangential, by_p = 2.0 * k * wind;
      derivatives->by_tangential_speed = {by_t * c.lift, by_t * c.drag,
                                          by_t * (c.lift * cos_pitch_ + c.drag * sin_pitch_)};
      derivatives->by_vertical_speed = {by_p * c.lift, by_p * c.drag,
                                        by_p * (c.lift * cos_pitch_ + c.drag * sin_pitch_)};
    }
    if (state) *state = {0.0, 0.0, pitch, c.lift, c.drag, 1.0, loads};
    return loads;
  }
  // φ = atan(w/U_t) for the turning rotor (cheaper than atan2, equal to round-off), atan2
  // where U_t ≤ 0.
  const double phi = tangential > 0.0 ? std::atan(wind / tangential)
                     : speed > 0.0    ? std::atan2(wind, tangential)
                                      : 0.0;
  const PolarCoefficients c = polar.coefficients(pitch - phi);
  loads.lift = k * speed * (c.lift * tangential - c.drag * wind);
  loads.drag = k * speed * (c.lift * wind + c.drag * tangential);
  loads.normal = loads.lift * cos_pitch_ + loads.drag * sin_pitch_;
  if (state) *state = {0.0, phi, pitch - phi, c.lift, c.drag, 1.0, loads};
  if (derivatives) {
    if (!(speed > 0.0)) {
      *derivatives = {};
      return loads;
    }
    // ∂W/∂U = U/W; ∂φ/∂U_t = −w/W², ∂φ/∂w = U_t/W²; α_e = θ − φ.
    const double w_t = tangential / speed, w_p = wind / speed;
    const double alpha_t = wind / (speed * speed), alpha_p = -tangential / (speed * speed);
    const double z = c.lift * tangential - c.drag * wind;
    const double t = c.lift * wind + c.drag * tangential;
    SectionLoads& dt = derivatives->by_tangential_speed;
    SectionLoads& dp = derivatives->by_vertical_speed;
    dt.lift = k * (w_t * z +
                   speed * ((c.lift_slope * tangential - c.drag_slope * wind) * alpha_t + c.lift));
    dp.lift = k * (w_p * z +
                   speed * ((c.lift_slope * tangential - c.drag_slope * wind) * alpha_p - c.drag));
    dt.drag = k * (w_t * t +
                   speed * ((c.lift_slope * wind + c.drag_slope * tangential) * alpha_t + c.drag));
    dp.drag = k * (w_p * t +
                   speed * ((c.lift_slope * wind + c.drag_slope * tangential) * alpha_p + c.lift));
    dt.normal = dt.lift * cos_pitch_ + dt.drag * sin_pitch_;
    dp.normal = dp.lift * cos_pitch_ + dp.drag * sin_pitch_;
  }
  return loads;
}

// The annulus of station x for the BEMT (D68), kept clear of the tip where F = 0.
BemtSection BladeElementAerodynamics::bemt_section(double x, const SectionGeometry& g,
                                                   double tangential, double vertical) const {
  BemtSection section;
  section.rotor_radius = rotor_radius();
  section.radius = std::min(hub_radius_ + x, section.rotor_radius * (1.0 - kTipOffset));
  section.num_blades = options_.num_blades;
  section.chord = g.chord;  // the local solidity N_b c(x)/(2π r_s) (D107)
  section.pitch = g.pitch;
  section.tangential_speed = tangential;
  section.climb_speed = vertical;
  section.air_density = air_density_;
  return section;
}

BemtOptions BladeElementAerodynamics::bemt_options(const BemtSection& section) const {
  BemtOptions bemt;
  bemt.tip_loss = options_.tip_loss;
  bemt.root_loss = options_.root_loss && section.radius > hub_radius_;
  bemt.root_radius = hub_radius_;
  return bemt;
}

// The inflow angle of station x by BEMT (D68), from the warm start, which is updated.
BemtAngle BladeElementAerodynamics::bemt_angle(double x, const SectionGeometry& g,
                                               double tangential, double vertical,
                                               InflowStart& warm_start,
                                               const BemtNewtonState* continued) const {
  const BemtSection section = bemt_section(x, g, tangential, vertical);
  BemtOptions bemt = bemt_options(section);
  bemt.angle_tolerance = kBemtTolerance;
  return continued ? solve_bemt_inflow_angle(section, g.polar(), bemt, warm_start, *continued)
                   : solve_bemt_inflow_angle(section, g.polar(), bemt, warm_start);
}

// (D65)–(D66) at the inflow angle φ: W = U_t/cos φ, so f_z = ½ρc (U_t/cos φ)² (C_L cos φ −
// C_D sin φ) and f_t likewise (element() with w = U_t tan φ, without the tan and atan2).
SectionLoads BladeElementAerodynamics::element_at_angle(const SectionGeometry& g, double tangential,
                                                        double phi) const {
  return element_at_angle(g.chord, tangential, std::sin(phi), std::cos(phi),
                          g.polar().coefficients(g.pitch - phi));
}

SectionLoads BladeElementAerodynamics::element_at_angle(double chord, double tangential,
                                                        double sin_phi, double cos_phi,
                                                        const PolarCoefficients& c) const {
  const double q = 0.5 * air_density_ * chord * tangential * tangential / (cos_phi * cos_phi);
  SectionLoads loads;
  loads.lift = q * (c.lift * cos_phi - c.drag * sin_phi);
  loads.drag = q * (c.lift * sin_phi + c.drag * cos_phi);
  loads.normal = loads.lift * cos_pitch_ + loads.drag * sin_pitch_;
  return loads;
}

// No inflow, or the uniform inflow (already in `vertical`).
BladeElementAerodynamics::StationState BladeElementAerodynamics::plain_station(
    double x, double tangential, double vertical) const {
  StationState state;
  element(section_geometry(x), tangential, vertical, nullptr, &state);
  return state;
}

BladeElementAerodynamics::StationState BladeElementAerodynamics::bemt_station(
    double x, double tangential, double vertical) const {
  // A rotor not turning forward at this station: the BEMT loading ∝ U_t² has fallen to 0 and
  // so has v_i (D68).
  if (!(tangential > 0.0)) return plain_station(x, tangential, vertical);
  StationState state;
  const SectionGeometry g = section_geometry(x);
  const BemtSection section = bemt_section(x, g, tangential, vertical);
  BemtOptions bemt = bemt_options(section);
  bemt.angle_tolerance = kBemtTolerance;
  const BemtSolution s = solve_bemt_section(section, g.polar(), bemt);
  element(g, tangential, vertical + s.induced_velocity, nullptr, &state);
  state.induced_velocity = s.induced_velocity;
  state.loss_factor = s.loss_factor;
  return state;
}

SectionLoads BladeElementAerodynamics::plain_station_loads(double x, double tangential,
                                                           double vertical) const {
  try {
    return element(section_geometry(x), tangential, vertical, nullptr, nullptr);
  } catch (const RunError& error) {
    rethrow_at_station(error, x, hub_radius_ + x);
  }
}

SectionLoads BladeElementAerodynamics::bemt_station_loads(double x, double tangential,
                                                          double vertical, InflowStart& warm_start,
                                                          const BemtNewtonState* continued) const {
  try {
    const SectionGeometry g = section_geometry(x);
    if (!(tangential > 0.0)) return element(g, tangential, vertical, nullptr, nullptr);
    const BemtAngle angle = bemt_angle(x, g, tangential, vertical, warm_start, continued);
    const double phi = angle.inflow_angle;
    if (options_.zero_inflow_angle) {
      return element(g, tangential, tangential * std::tan(phi), nullptr, nullptr);
    }
    if (angle.has_section_values) {
      return element_at_angle(g.chord, tangential, angle.sin_inflow_angle, angle.cos_inflow_angle,
                              angle.coefficients);
    }
    return element_at_angle(g, tangential, phi);
  } catch (const RunError& error) {
    rethrow_at_station(error, x, hub_radius_ + x);
  }
}

SectionLoadDerivatives BladeElementAerodynamics::plain_station_load_derivatives(
    double x, double tangential, double vertical) const {
  SectionLoadDerivatives d;
  try {
    element(section_geometry(x), tangential, vertical, &d, nullptr);
  } catch (const RunError& error) {
    rethrow_at_station(error, x, hub_radius_ + x);
  }
  return d;
}

// BEMT (D72): v_i(U_t, U_p) per station, so the loads' total derivatives carry
// ∂f/∂w · ∂v_i/∂U; ∂v_i/∂U follows from v_i = U_t tan φ − U_p and the implicit derivative of
// the annulus residual G(φ; U_t, U_p) = 0 (bemt.hpp): ∂φ/∂U = −G_U/G_φ, with the analytic
// partials of G (bemt_residual_partials).
SectionLoadDerivatives BladeElementAerodynamics::bemt_station_load_derivatives(
    double x, double tangential, double vertical, InflowStart& warm_start) const {
  SectionLoadDerivatives d;
  double phi = 0.0;
  BemtResidual g;  // G's partials at (or within the tolerance of) φ
  g.by_angle = 0.0;
  const SectionGeometry geometry = section_geometry(x);
  try {
    if (!(tangential > 0.0)) {
      element(geometry, tangential, vertical, &d, nullptr);
      return d;
    }
    const BemtAngle angle = bemt_angle(x, geometry, tangential, vertical, warm_start);
    phi = angle.inflow_angle;
    if (angle.has_partials) g = angle.partials;
  } catch (const RunError& error) {
    rethrow_at_station(error, x, hub_radius_ + x);
  }
  const double tan_phi = std::tan(phi);
  element(geometry, tangential, tangential * tan_phi, &d, nullptr);
  if (g.by_angle == 0.0) {
    // The last iterate more than the tolerance from φ (a Newton step accepted by its error
    // bound), or none (φ_0 exact, the Brent fallback): the partials at φ itself.
    const BemtSection section = bemt_section(x, geometry, tangential, vertical);
    g = bemt_residual_partials(section, geometry.polar(), bemt_options(section), phi);
  }
  if (!(std::isfinite(g.by_angle) && g.by_angle != 0.0)) return d;  // the frozen-inflow partials
  const double phi_t = -g.by_tangential_speed / g.by_angle;
  const double phi_p = -g.by_climb_speed / g.by_angle;
  const double sec2 = 1.0 + tan_phi * tan_phi;
  const double inflow_t = tan_phi + tangential * sec2 * phi_t;  // ∂v_i/∂U_t [-]
  const double wind_p = tangential * sec2 * phi_p;              // ∂(U_p + v_i)/∂U_p [-]
  const SectionLoads by_wind = d.by_vertical_speed;
  d.by_tangential_speed.lift += by_wind.lift * inflow_t;
  d.by_tangential_speed.drag += by_wind.drag * inflow_t;
  d.by_tangential_speed.normal += by_wind.normal * inflow_t;
  d.by_vertical_speed = {by_wind.lift * wind_p, by_wind.drag * wind_p, by_wind.normal * wind_p};
  return d;
}

// element() restricted to the loads and their w-partials (U_t fixed), for U_t > 0:
// φ = atan(w/U_t), W = √(U_t² + w²); the same formulas as element()'s by_vertical_speed.
SectionLoads BladeElementAerodynamics::element_by_wind(const SectionGeometry& g, double tangential,
                                                       double wind, SectionLoads& by_wind) const {
  if (options_.zero_inflow_angle || !(tangential > 0.0)) {
    SectionLoadDerivatives d;
    const SectionLoads loads = element(g, tangential, wind, &d, nullptr);
    by_wind = d.by_vertical_speed;
    return loads;
  }
  const double k = 0.5 * air_density_ * g.chord;
  const double speed2 = tangential * tangential + wind * wind;
  const double speed = std::sqrt(speed2);  // W [m/s]
  const PolarCoefficients c = g.polar().coefficients(g.pitch - std::atan(wind / tangential));
  const double z = c.lift * tangential - c.drag * wind;
  const double t = c.lift * wind + c.drag * tangential;
  SectionLoads loads;
  loads.lift = k * speed * z;
  loads.drag = k * speed * t;
  loads.normal = loads.lift * cos_pitch_ + loads.drag * sin_pitch_;
  // ∂W/∂w = w/W, ∂α_e/∂w = −U_t/W².
  const double w_p = wind / speed, alpha_p = -tangential / speed2;
  by_wind.lift =
      k *
      (w_p * z + speed * ((c.lift_slope * tangential - c.drag_slope * wind) * alpha_p - c.drag));
  by_wind.drag =
      k *
      (w_p * t + speed * ((c.lift_slope * wind + c.drag_slope * tangential) * alpha_p + c.lift));
  by_wind.normal = by_wind.lift * cos_pitch_ + by_wind.drag * sin_pitch_;
  return loads;
}

// docs/model.md (D70): g(v) = v − v_i^momentum(T(v), ḣ) with T(v) = N_b Σ_g W_g f_z(U_t,g,
// U_p,g + v). T falls as v grows (the sections' angle of attack falls), v_i^momentum grows with
// T, so g is increasing (g' = 1 − v_T T' ≥ 1) and its root unique: the safeguarded Newton
// iteration (root_finding.hpp) with that slope, from the warm start (the previous evaluation's
// v_i) or 0, converges to 1e-12 m/s whatever the start, usually in 2 thrust sums warm.
UniformInflow BladeElementAerodynamics::uniform_inflow(
    const Eigen::Ref<const Eigen::VectorXd>& stations,
    const Eigen::Ref<const Eigen::VectorXd>& weights,
    const Eigen::Ref<const Eigen::VectorXd>& tangential,
    const Eigen::Ref<const Eigen::VectorXd>& vertical, double climb_rate, double warm_start,
    StationLoadBuffers buffers) const {
  const double area = disc_area();
  const Eigen::Index size = stations.size();
  const auto grid_size = static_cast<std::size_t>(size);
  const bool keep = buffers.loads.size() >= grid_size && buffers.by_inflow.size() >= grid_size;
  UniformInflowMemory* const memory = keep && buffers.lift_rate_tangential.size() >= grid_size &&
                                              buffers.lift_rate_vertical.size() >= grid_size
                                          ? buffers.memory
                                          : nullptr;
  int passes = 0;
  double thrust = 0.0, thrust_by_inflow = 0.0, pass_inflow = 0.0, pass_slope = 0.0;
  // w = T/(2ρA) as momentum_inflow() forms it, so that the unchecked curve below gives its
  // answer bit for bit; momentum_inflow() itself only where it must report bad input.
  const double loading_per_thrust = 1.0 / (2.0 * air_density_ * area);  // [1/(kg/m)]
  const auto momentum = [&](double t) {
    const double loading = t * loading_per_thrust;
    if (!(std::isfinite(loading) && std::isfinite(climb_rate) && loading_per_thrust > 0.0 &&
          loading_per_thrust < std::numeric_limits<double>::infinity())) {
      return momentum_inflow(t, climb_rate, air_density_, area);  // throws the reason
    }
    MomentumInflow inflow = momentum_inflow_of_loading(loading, climb_rate);
    inflow.by_thrust *= loading_per_thrust;
    return inflow;
  };
  // One pass over the stations at v: T(v) and T'(v) (and the loads when kept).
  const auto pass = [&](double v) {
    thrust = thrust_pass(stations, weights, tangential, vertical, v, buffers, thrust_by_inflow);
    ++passes;
    pass_inflow = v;
    if (!std::isfinite(thrust)) {
      throw RunError("uniform inflow: the blade-element thrust is " + format_number(thrust) +
                     " N at v_i = " + format_number(v) + " m/s");
    }
  };
  // g(v) and g'(v) from the pass at v.
  MomentumInflow m;
  const auto residual_of_pass = [&](double v, double& slope) {
    m = momentum(thrust);
    slope = 1.0 - m.by_thrust * thrust_by_inflow;
    pass_slope = slope;
    return v - m.induced_velocity;
  };
  const auto residual = [&](double v, double& slope) {
    pass(v);
    return residual_of_pass(v, slope);
  };
  // The answer from the last pass at root − step: its thrust and loads to first order in the
  // step (|step| ≤ 1e-7 m/s or so: the error is round-off).
  UniformInflow result;
  const auto finish = [&](double root, double step) {
    result.induced_velocity = root;
    result.thrust = thrust + step * thrust_by_inflow;
    if (keep) {
      for (Eigen::Index g = 0; g < size; ++g) {
        SectionLoads& l = buffers.loads[g];
        const SectionLoads& d = buffers.by_inflow[g];
        l.lift += step * d.lift;
        l.drag += step * d.drag;
        l.normal += step * d.normal;
      }
    }
  };
  constexpr double kTolerance = 1e-12;  // [m/s]
  bool solved = false;
  double start = std::isfinite(warm_start) ? warm_start : 0.0;
  if (memory && memory->valid) {
    // (D70a): the first-order prediction from the last solve, Δv = (v_T ΔT + v_V Δḣ)/(1 − v_T T_v),
    // ΔT = N_b Σ W (∂ℓ/∂U_t ΔU_t + ∂ℓ/∂U_p ΔU_p) (the rates' sum at these speeds less the
    // kept one), then one pass and a Newton step δ,
    // accepted when its error bound K δ² is below the tolerance (bemt_acceptance.hpp's rule,
    // K from this slope and the last solve's, at least 1 s/m). Until the answer is in, the
    // memory is marked stale.
    memory->valid = false;
    const UniformInflow& last = memory->last;
    const double change =
        blade_element_detail::lift_rate_sum(tangential, vertical, buffers) - memory->lift_rate_sum;
    const double predicted =
        last.induced_velocity + (last.by_thrust * options_.num_blades * change +
                                 last.by_climb_speed * (climb_rate - memory->climb_rate)) /
                                    (1.0 - last.by_thrust * last.thrust_by_inflow);
    if (std::isfinite(predicted)) {
      start = predicted;
      pass(predicted);
      double step = 0.0, estimate = 0.0, slope = 0.0;
      bool upper_root = true;
      if (climb_rate >= 0.0 && thrust >= 0.0 && 2.0 * predicted + climb_rate > 0.0) {
        // Climb or hover with upward thrust (D70b): the step on r(v) = v² + V v − T(v)/(2ρA)
        // = g(v) (v + v_m + V), whose root above −V/2 is g's, needs no square root: the
        // solve waits on one division after the pass, not on the momentum curve's root and
        // two divisions. Its slope at the last solve's pass from that pass's v, V and T_v.
        const double r =
            predicted * (predicted + climb_rate) - thrust * loading_per_thrust;        // [m²/s²]
        slope = 2.0 * predicted + climb_rate - loading_per_thrust * thrust_by_inflow;  // [m/s]
        step = -r / slope;
        const double last_slope = 2.0 * memory->pass_inflow + memory->climb_rate -
                                  loading_per_thrust * last.thrust_by_inflow;
        estimate =
            bemt_acceptance::curvature_between(memory->pass_inflow, last_slope, predicted, slope);
        upper_root =
            2.0 * (predicted + step) + climb_rate > 0.0 && thrust + step * thrust_by_inflow >= 0.0;
        pass_slope = std::numeric_limits<double>::quiet_NaN();  // g' not formed
      } else {
        step = -residual_of_pass(predicted, slope) / slope;
        estimate = bemt_acceptance::curvature_between(memory->pass_inflow, memory->pass_slope,
                                                      predicted, slope);
      }
      const double bound = std::max(std::isfinite(estimate) ? estimate : 0.0, 1.0);
      if (std::isfinite(step) && upper_root &&
          (std::abs(step) <= kTolerance ||
           bemt_acceptance::kCurvatureSafety * bound * step * step <= kTolerance)) {
        finish(predicted + step, step);
        solved = true;
      }
    }
  }
  if (!solved) {
    const auto no_bracket = [&](double end) {
      return RunError(
          "uniform inflow: no induced velocity balances momentum and blade-element thrust "
          "(searched to " +
          format_number(end) + " m/s)");
    };
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    const NewtonRootResult root = find_root_newton(residual, start, -kInfinity, kInfinity, -1.0,
                                                   1.0, kTolerance, 500, no_bracket);
    if (std::isfinite(root.last_point)) {
      finish(root.root, root.step);
    } else {
      double slope = 0.0;
      residual(root.root, slope);
      finish(root.root, 0.0);
    }
  }
  result.passes = passes;
  // The partials at the answer. In climb or hover with upward thrust v² + V v = w gives them
  // from v alone, ∂v/∂w = 1/(V + 2v), ∂v/∂V = −v/(V + 2v) (D67), without a second curve
  // evaluation; v is the root to the tolerance, as the thrust at it is.
  const double climb_sum = climb_rate + 2.0 * result.induced_velocity;  // V + 2v [m/s]
  if (result.thrust >= 0.0 && climb_rate >= 0.0 && climb_sum > 0.0 && std::isfinite(climb_sum)) {
    const double by_loading = 1.0 / climb_sum;
    result.by_thrust = by_loading * loading_per_thrust;
    result.by_climb_speed = -result.induced_velocity * by_loading;
  } else {
    m = momentum(result.thrust);
    result.by_thrust = m.by_thrust;
    result.by_climb_speed = m.by_climb_speed;
  }
  result.thrust_by_inflow = thrust_by_inflow;
  if (memory) {
    const double rate_sum = blade_element_detail::lift_rate_sum(tangential, vertical, buffers);
    *memory = {true, result, climb_rate, pass_inflow, pass_slope, rate_sum};
  }
  return result;
}

}  // namespace rotorbeam
