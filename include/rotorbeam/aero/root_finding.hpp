#pragma once
// Bracketed scalar root finding: Brent's method (R. P. Brent, "Algorithms for Minimization
// without Derivatives", Prentice-Hall 1973, ch. 4; the "zeroin" of Forsythe, Malcolm and
// Moler 1977). Inverse quadratic interpolation or the secant step where they make progress,
// bisection otherwise, so a continuous function with a sign change in [a, b] always converges,
// in at most about (log2((b − a)/tolerance))² evaluations and usually in far fewer.
// The rotor-aerodynamics solvers use it as the fallback of a safeguarded Newton iteration
// (find_root_newton below), which keeps Brent's guarantee and converges in 1–3 evaluations
// from a good start.
// It lives in aero/ with its main users; the beam (model/) uses none of it, and the analyses
// (analysis/: Campbell crossings, the hover and climb trims) reach it through their
// dependency on model → aero. Header-only.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "rotorbeam/errors.hpp"

namespace rotorbeam {

struct RootBracketResult {
  double root = 0.0;    ///< x with f(x) ≈ 0 (units of x)
  double value = 0.0;   ///< f(root) (units of f)
  int evaluations = 0;  ///< calls of f made by the search (the two end values are given)
};

/// A root of the continuous function f in [a, b], given fa = f(a) and fb = f(b) of opposite
/// signs (or one of them zero). Stops when the bracket around the root is narrower than
/// 2 (2ε|x| + tolerance/2), so `tolerance` is an absolute tolerance on x (units of x).
/// InputError if the ends do not bracket a root; RunError if f returns a non-finite value
/// or max_evaluations is reached (cannot happen for tolerance > 0 and a sane budget, since
/// the bisection fallback halves the bracket at least every other step).
template <class Function>
RootBracketResult find_root_brent(Function&& f, double a, double b, double fa, double fb,
                                  double tolerance, int max_evaluations = 500) {
  constexpr double epsilon = std::numeric_limits<double>::epsilon();
  if (!(std::isfinite(a) && std::isfinite(b) && std::isfinite(fa) && std::isfinite(fb))) {
    throw InputError("root find: the bracket ends and their function values must be finite");
  }
  if (fa == 0.0) return {a, fa, 0};
  if (fb == 0.0) return {b, fb, 0};
  if ((fa > 0.0) == (fb > 0.0)) {
    std::ostringstream message;
    message << "root find: f(" << a << ") = " << fa << " and f(" << b << ") = " << fb
            << " have the same sign, so [a, b] does not bracket a root";
    throw InputError(message.str());
  }
  if (!(tolerance >= 0.0)) throw InputError("root find: the tolerance must be >= 0");

  // b is the best estimate, c the other end of the bracket, a the previous b.
  double c = a;
  double fc = fa;
  double step = b - a;        // the last step taken
  double step_before = step;  // the one before it
  int evaluations = 0;
  while (true) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      step = step_before = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b the end with the smaller residual
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tolerance_here = 2.0 * epsilon * std::abs(b) + 0.5 * tolerance;
    const double half_width = 0.5 * (c - b);
    if (std::abs(half_width) <= tolerance_here || fb == 0.0) return {b, fb, evaluations};
    if (evaluations >= max_evaluations) {
      std::ostringstream message;
      message << "root find: no convergence after " << evaluations << " evaluations (bracket ["
              << std::min(b, c) << ", " << std::max(b, c) << "])";
      throw RunError(message.str());
    }

    if (std::abs(step_before) >= tolerance_here && std::abs(fa) > std::abs(fb)) {
      // Interpolate: the secant through (a, b) when a = c, else inverse quadratic through
      // (a, b, c). p/q is the proposed step from b.
      const double s = fb / fa;
      double p;
      double q;
      if (a == c) {
        p = 2.0 * half_width * s;
        q = 1.0 - s;
      } else {
        const double qa = fa / fc;
        const double r = fb / fc;
        p = s * (2.0 * half_width * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) {
        q = -q;
      } else {
        p = -p;
      }
      // Accept the interpolation only if it falls well inside the bracket and shrinks faster
      // than the step before last; otherwise bisect.
      if (2.0 * p < std::min(3.0 * half_width * q - std::abs(tolerance_here * q),
                             std::abs(step_before * q))) {
        step_before = step;
        step = p / q;
      } else {
        step = step_before = half_width;
      }
    } else {
      step = step_before = half_width;
    }
    a = b;
    fa = fb;
    b += std::abs(step) > tolerance_here ? step
                                         : (half_width > 0.0 ? tolerance_here : -tolerance_here);
    fb = f(b);
    ++evaluations;
    if (!std::isfinite(fb)) {
      std::ostringstream message;
      message << "root find: the function is not finite at x = " << b;
      throw RunError(message.str());
    }
  }
}

struct NewtonRootResult {
  double root = 0.0;  ///< x with f(x) ≈ 0 (units of x)
  /// Where f was last evaluated (units of x), root = last_point + step: a caller that keeps
  /// what f computed at its last call may correct it to the root to first order in `step`.
  /// NaN when the root came from the Brent fallback (then evaluate again at the root).
  double last_point = 0.0;
  double step = 0.0;    ///< root − last_point (units of x)
  int evaluations = 0;  ///< calls of f (and of the value-only fallback)
};

/// A root of f in the bracket [low, high] by a safeguarded Newton iteration: Newton steps
/// x − f/f′ with the analytic slope while they stay strictly inside the bracket (shrunk at
/// every evaluation by the sign of f) and at least halve |f|; otherwise Brent's method on the
/// bracket (find_root_brent), so convergence is that of Brent's method. `f(x, slope)` returns
/// f(x) and sets slope = f′(x) (a non-finite or zero slope also hands over to Brent).
///
/// `low_sign` and `high_sign` are the signs of f at the ends (opposite; known from theory, so
/// the ends need not be evaluated unless the fallback needs them); an end may be infinite
/// (then the fallback first doubles a step from the last point towards it until f changes
/// sign). The search starts at `guess` (clamped into the bracket; NaN: the midpoint or, with
/// an infinite end, the finite one or 0).
///
/// Converged when the Newton step dx is at most `tolerance`, or when it shrank quadratically
/// (|dx| ≤ |dx_prev|/2) and the error it leaves, about |dx|³/dx_prev² for a quadratically
/// converging iteration, is below `tolerance`: the result's error is then far below
/// `tolerance`, whatever the start, so warm and cold starts agree to it. RunError if f is
/// not finite, the signs turn out wrong when the fallback evaluates an end (the message of
/// `no_bracket`, called with that end), or max_evaluations is reached.
template <class Function, class NoBracket>
NewtonRootResult find_root_newton(Function&& f, double guess, double low, double high,
                                  [[maybe_unused]] double low_sign, double high_sign,
                                  double tolerance, int max_evaluations, NoBracket&& no_bracket) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  NewtonRootResult result;
  // Orientation: s f increases from low to high.
  const double s = high_sign > 0.0 ? 1.0 : -1.0;
  double lo = low, hi = high;
  double f_lo = std::isfinite(low) ? std::numeric_limits<double>::quiet_NaN() : -s;
  double f_hi = std::isfinite(high) ? std::numeric_limits<double>::quiet_NaN() : s;
  double x = guess;
  if (!std::isfinite(x)) {
    x = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi)
        : std::isfinite(lo)                    ? lo
        : std::isfinite(hi)                    ? hi
                                               : 0.0;
  }
  x = std::clamp(x, lo, hi);
  // f at t with its slope, counted and checked; the bracket narrowed by its sign.
  const auto evaluate = [&](double t, double& slope) {
    const double v = f(t, slope);
    ++result.evaluations;
    if (!std::isfinite(v)) {
      std::ostringstream message;
      message << "root find: the function is not finite at x = " << t;
      throw RunError(message.str());
    }
    if (s * v < 0.0) {
      lo = t;
      f_lo = v;
    } else if (v != 0.0) {
      hi = t;
      f_hi = v;
    }
    return v;
  };
  const auto value = [&](double t) {
    double slope = 0.0;
    return evaluate(t, slope);
  };
  double previous_value = kInfinity;
  double previous_step = kInfinity;
  while (true) {
    if (result.evaluations >= max_evaluations) {
      std::ostringstream message;
      message << "root find: no convergence after " << result.evaluations
              << " evaluations (bracket [" << lo << ", " << hi << "])";
      throw RunError(message.str());
    }
    double slope = 0.0;
    const double g = evaluate(x, slope);
    if (g == 0.0) {
      result.root = result.last_point = x;
      result.step = 0.0;
      return result;
    }
    const double step = -g / slope;
    const double next = x + step;
    const double size = std::abs(step);
    // A step within the tolerance is taken whatever |f| did (at round-off it need not fall,
    // and x + step may round to x, an end of the bracket now).
    if (std::isfinite(step) &&
        (size <= tolerance || (lo < next && next < hi && std::abs(g) <= 0.5 * previous_value))) {
      if (size <= tolerance || (std::isfinite(previous_step) && size <= 0.5 * previous_step &&
                                size * size * size <= tolerance * previous_step * previous_step)) {
        result.root = next;
        result.last_point = x;
        result.step = step;
        return result;
      }
      previous_value = std::abs(g);
      previous_step = size;
      x = next;
      continue;
    }
    // Newton failed here: a bracket with both ends finite, then Brent's method on it.
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      const bool upwards = !std::isfinite(hi);  // the open side holds the root
      double width = std::max(
          {std::abs(g), std::abs(std::isfinite(step) ? step : 0.0), tolerance, 1e-3 * std::abs(x)});
      while (!std::isfinite(upwards ? hi : lo)) {
        if (result.evaluations >= max_evaluations || !std::isfinite(2.0 * width)) {
          std::ostringstream message;
          message << "root find: no sign change found from x = " << x << " towards "
                  << (upwards ? "+inf" : "-inf");
          throw RunError(message.str());
        }
        const double t = upwards ? x + width : x - width;
        const double v = value(t);
        if (v == 0.0) {
          result.root = t;
          result.last_point = std::numeric_limits<double>::quiet_NaN();
          result.step = 0.0;
          return result;
        }
        x = t;
        width *= 2.0;
      }
    }
    if (std::isnan(f_lo)) {
      f_lo = value(lo);
      if (s * f_lo > 0.0) throw no_bracket(lo);
    }
    if (std::isnan(f_hi)) {
      f_hi = value(hi);
      if (s * f_hi < 0.0) throw no_bracket(hi);
    }
    const RootBracketResult found = find_root_brent(
        value, lo, hi, f_lo, f_hi, tolerance, std::max(max_evaluations - result.evaluations, 1));
    result.root = found.root;
    result.last_point = std::numeric_limits<double>::quiet_NaN();
    result.step = 0.0;
    return result;
  }
}

}  // namespace rotorbeam
