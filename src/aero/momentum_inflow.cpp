#include "rotorbeam/aero/momentum_inflow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "aero/vortex_ring_fit.hpp"
#include "common/format.hpp"
#include "rotorbeam/aero/root_finding.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

using vortex_ring_fit::fit;
using vortex_ring_fit::fit_slope;
using vortex_ring_fit::kBlendSlope;
using vortex_ring_fit::kKappa;

// The curve for a disc loading w = v_h² ≥ 0 [m²/s²] and climb speed V [m/s]; by_loading is
// ∂v_i/∂w [s/m]. Every branch is written so that it loses no digits to cancellation.
struct UpwardThrustInflow {
  double velocity;
  double by_loading;
  double by_climb_speed;
  InflowBranch branch;
};

UpwardThrustInflow upward_thrust_inflow(double loading, double climb_speed) {
  if (climb_speed >= 0.0) {
    // v_i = −V/2 + √((V/2)² + w) = w / (V/2 + √((V/2)² + w)); from v² + V v = w,
    // ∂v/∂w = 1/(V + 2v), ∂v/∂V = −v/(V + 2v). At w = V = 0 the slope in w is +∞ (v = √w).
    // √((V/2)² + w) without hypot's cost; hypot where the squares could under- or overflow.
    const double half = 0.5 * climb_speed;
    double root = std::sqrt(half * half + loading);
    if (!(root > 1e-150 && root < 1e150)) root = std::hypot(half, std::sqrt(loading));
    // V + 2v = 2√(...) = 2 root, so v = w/(V/2 + root) and ∂v/∂w = 1/(2 root) share one
    // division (the BEMT residual calls this per station and evaluation).
    const double product = root * (half + root);
    if (product > 0.0 && product < kInfinity) {
      const double inverse = 1.0 / product;
      const double velocity = loading * root * inverse;
      const double by_loading = 0.5 * (half + root) * inverse;
      return {velocity, by_loading, -velocity * by_loading, InflowBranch::climb};
    }
    const double velocity = loading == 0.0 ? 0.0 : loading / (0.5 * climb_speed + root);
    const double denominator = climb_speed + 2.0 * velocity;
    return {velocity, denominator > 0.0 ? 1.0 / denominator : kInfinity,
            denominator > 0.0 ? -velocity / denominator : 0.0, InflowBranch::climb};
  }
  const double v_h = std::sqrt(loading);
  if (climb_speed + 2.0 * v_h < 0.0) {
    // v_i = a − b, a = −V/2 > v_h, b = √(a² − w) = √(a − v_h) √(a + v_h) > 0 (no underflow of
    // a² for tiny a), as w/(a + b); from v² + V v = −w: V + 2v = −2b, ∂v/∂w = 1/(2b),
    // ∂v/∂V = v/(2b).
    const double a = -0.5 * climb_speed;
    const double b = std::sqrt(a - v_h) * std::sqrt(a + v_h);
    const double velocity = loading / (a + b);
    if (b == 0.0) return {velocity, kInfinity, kInfinity, InflowBranch::windmill};
    return {velocity, 0.5 / b, 0.5 * velocity / b, InflowBranch::windmill};
  }
  // Vortex-ring state: here v_h > 0 since −2 v_h ≤ V < 0. v = v_h f(x), x = V/v_h:
  // ∂v/∂V = f'(x), ∂v/∂v_h = f − x f', ∂v/∂w = (f − x f')/(2 v_h).
  const double x = std::clamp(climb_speed / v_h, -2.0, 0.0);
  const double ratio = fit(x) / kKappa + kBlendSlope * x;
  const double ratio_slope = fit_slope(x) / kKappa + kBlendSlope;
  return {v_h * ratio, (ratio - x * ratio_slope) / (2.0 * v_h), ratio_slope,
          InflowBranch::vortex_ring};
}

void require_disc(double air_density, double disc_area, const char* where) {
  if (!(std::isfinite(air_density) && air_density > 0.0)) {
    throw InputError(std::string(where) + ": air density = " + format_precise(air_density) +
                     " kg/m^3 must be > 0 and finite");
  }
  if (!(std::isfinite(disc_area) && disc_area > 0.0)) {
    throw InputError(std::string(where) + ": disc area = " + format_precise(disc_area) +
                     " m^2 must be > 0 and finite");
  }
}

}  // namespace

double hover_induced_velocity(double thrust, double air_density, double disc_area) {
  require_disc(air_density, disc_area, "hover induced velocity");
  if (!std::isfinite(thrust)) {
    throw InputError("hover induced velocity: thrust = " + format_precise(thrust) +
                     " N must be finite");
  }
  const double loading = thrust / (2.0 * air_density * disc_area);
  return std::copysign(std::sqrt(std::abs(loading)), thrust);
}

MomentumInflow momentum_inflow(double thrust, double climb_speed, double air_density,
                               double disc_area) {
  require_disc(air_density, disc_area, "momentum inflow");
  if (!std::isfinite(thrust) || !std::isfinite(climb_speed)) {
    throw InputError("momentum inflow: thrust = " + format_precise(thrust) +
                     " N and climb speed = " + format_precise(climb_speed) + " m/s must be finite");
  }
  const double loading_per_thrust = 1.0 / (2.0 * air_density * disc_area);  // [1/(kg/m)]
  const double loading = thrust * loading_per_thrust;
  if (!std::isfinite(loading)) {
    throw RunError("momentum inflow: the disc loading T/(2 rho A) overflows (T = " +
                   format_precise(thrust) + " N, A = " + format_precise(disc_area) + " m^2)");
  }
  MomentumInflow result = momentum_inflow_of_loading(loading, climb_speed);
  result.by_thrust *= loading_per_thrust;
  return result;
}

MomentumInflow momentum_inflow_of_loading(double loading, double climb_speed) {
  // Mirror a downward thrust: v_i(w, V) = −v_i(−w, −V); both partial derivatives keep their sign.
  const bool mirrored = loading < 0.0;
  const UpwardThrustInflow up = mirrored ? upward_thrust_inflow(-loading, -climb_speed)
                                         : upward_thrust_inflow(loading, climb_speed);
  MomentumInflow result;
  result.induced_velocity = mirrored ? -up.velocity : up.velocity;
  result.by_thrust = up.by_loading;
  result.by_climb_speed = up.by_climb_speed;
  result.branch = up.branch;
  result.mirrored = mirrored;
  return result;
}

double ideal_power(double thrust, double climb_speed, double air_density, double disc_area) {
  const MomentumInflow inflow = momentum_inflow(thrust, climb_speed, air_density, disc_area);
  return thrust * (climb_speed + inflow.induced_velocity);
}

CoupledInflowSolution solve_coupled_inflow(const std::function<double(double)>& thrust_of_inflow,
                                           double climb_speed, double air_density, double disc_area,
                                           const CoupledInflowOptions& options) {
  require_disc(air_density, disc_area, "coupled inflow");
  if (!std::isfinite(climb_speed)) {
    throw InputError("coupled inflow: climb speed = " + format_precise(climb_speed) +
                     " m/s must be finite");
  }
  if (!(options.tolerance > 0.0 && std::isfinite(options.tolerance))) {
    throw InputError("coupled inflow: tolerance = " + format_precise(options.tolerance) +
                     " m/s must be > 0 and finite");
  }
  if (options.max_evaluations < 2) throw InputError("coupled inflow: max_evaluations must be >= 2");
  if (!thrust_of_inflow) throw InputError("coupled inflow: no thrust function given");

  int evaluations = 0;
  const auto thrust_at = [&](double induced_velocity) {
    const double thrust = thrust_of_inflow(induced_velocity);
    ++evaluations;
    if (!std::isfinite(thrust)) {
      throw RunError("coupled inflow: the thrust function returned " + format_precise(thrust) +
                     " N at v_i = " + format_precise(induced_velocity) + " m/s");
    }
    return thrust;
  };
  const auto residual = [&](double induced_velocity) {
    return induced_velocity -
           momentum_inflow(thrust_at(induced_velocity), climb_speed, air_density, disc_area)
               .induced_velocity;
  };

  // g(0) = −inflow(T(0)); the root lies on the side where the inflow of T(0) points.
  const double start_inflow =
      momentum_inflow(thrust_at(0.0), climb_speed, air_density, disc_area).induced_velocity;
  double near_end = 0.0;
  double near_value = -start_inflow;
  double root = 0.0;
  if (start_inflow != 0.0) {
    // Step away from 0 by |inflow(T(0))| (the fixed-point iterate), doubling until g changes sign.
    const double direction = start_inflow > 0.0 ? 1.0 : -1.0;
    double step = std::max(std::abs(start_inflow), options.tolerance);
    double far_end = direction * step;
    double far_value = residual(far_end);
    while ((far_value > 0.0) == (near_value > 0.0) && far_value != 0.0) {
      if (evaluations >= options.max_evaluations || !std::isfinite(2.0 * step)) {
        throw RunError("coupled inflow: no induced velocity balances the thrust up to |v_i| = " +
                       format_precise(std::abs(far_end)) +
                       " m/s (does the thrust grow as fast as v_i^2?)");
      }
      near_end = far_end;
      near_value = far_value;
      step *= 2.0;
      far_end = direction * step;
      far_value = residual(far_end);
    }
    const RootBracketResult found =
        find_root_brent(residual, near_end, far_end, near_value, far_value, options.tolerance,
                        std::max(options.max_evaluations - evaluations, 1));
    root = found.root;
  }
  CoupledInflowSolution solution;
  solution.induced_velocity = root;
  solution.thrust = thrust_at(root);
  solution.inflow = momentum_inflow(solution.thrust, climb_speed, air_density, disc_area);
  solution.residual = root - solution.inflow.induced_velocity;
  solution.evaluations = evaluations;
  return solution;
}

double coupled_inflow_sensitivity(const MomentumInflow& at_solution, double thrust_by_inflow,
                                  double thrust_by_parameter, double climb_speed_by_parameter) {
  const double denominator = 1.0 - at_solution.by_thrust * thrust_by_inflow;
  const double numerator = at_solution.by_thrust * thrust_by_parameter +
                           at_solution.by_climb_speed * climb_speed_by_parameter;
  const double sensitivity = numerator / denominator;
  if (denominator == 0.0 || !std::isfinite(sensitivity)) {
    throw RunError("coupled inflow sensitivity: 1 - (dv_i/dT)(dT/dv_i) = " +
                   format_precise(denominator) + " and the numerator " + format_precise(numerator) +
                   " give no finite derivative (the coupled inflow is not locally unique)");
  }
  return sensitivity;
}

}  // namespace rotorbeam
