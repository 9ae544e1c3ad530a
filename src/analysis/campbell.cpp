#include "rotorbeam/analysis/campbell.hpp"

#include <cmath>
#include <string>

#include "common/format.hpp"
#include "rotorbeam/aero/root_finding.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {

void CampbellOptions::validate(int model_size) const {
  if (speeds.empty()) throw InputError("--speeds: no speed given");
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    if (!std::isfinite(speeds[i]) || speeds[i] < 0.0) {
      throw InputError("--speeds: " + format_number(speeds[i]) +
                       " rad/s: a speed must be finite and ≥ 0");
    }
    if (i > 0 && speeds[i] <= speeds[i - 1]) {
      throw InputError("--speeds: must increase (" + format_number(speeds[i - 1]) + " then " +
                       format_number(speeds[i]) + " rad/s)");
    }
  }
  if (num_modes < 1 || num_modes > model_size) {
    throw InputError("--modes = " + std::to_string(num_modes) + ": must be between 1 and " +
                     std::to_string(model_size) + ", the beam coordinates of this model");
  }
  if (max_harmonic < 1)
    throw InputError("--harmonics = " + std::to_string(max_harmonic) + ": must be ≥ 1");
}

CampbellDiagram campbell_diagram(const HubBeamSystem& system, const CampbellOptions& options) {
  RotatingFrequencies solver(system);
  options.validate(solver.size());
  const int modes = options.num_modes;
  const auto count = static_cast<Eigen::Index>(options.speeds.size());
  CampbellDiagram diagram;
  Eigen::MatrixXd squared(count, modes);
  Eigen::Index done = 0;
  for (; done < count; ++done) {
    if (options.stop_requested != nullptr && options.stop_requested->load()) {
      diagram.interrupted = true;
      break;
    }
    squared.row(done) = solver.squared_frequencies(options.speeds[done]).head(modes).transpose();
    if (options.progress) options.progress(done + 1, options.speeds.size());
  }
  diagram.speeds = Eigen::Map<const Eigen::VectorXd>(options.speeds.data(), done);
  squared.conservativeResize(done, modes);
  diagram.frequencies =
      squared.unaryExpr([](double w2) { return w2 >= 0.0 ? std::sqrt(w2) : std::nan(""); });

  // Refine between samples on the model itself: ω_k(Ω) is smooth in Ω.
  const auto squared_at = [&](int mode, double speed) {
    return solver.squared_frequencies(speed)[mode];
  };
  for (int k = 0; k < modes; ++k) {
    for (Eigen::Index i = 0; i + 1 < done; ++i) {
      const double a = diagram.speeds[i], b = diagram.speeds[i + 1];
      const double wa = squared(i, k), wb = squared(i + 1, k);
      const double tolerance = 1e-12 * std::max(1.0, b);
      if ((wa > 0.0) != (wb > 0.0)) {
        const RootBracketResult root =
            find_root_brent([&](double s) { return squared_at(k, s); }, a, b, wa, wb, tolerance);
        diagram.divergences.push_back({k + 1, root.root});
      }
    }
    for (int n = 1; n <= options.max_harmonic; ++n) {
      // g(Ω) = ω_k(Ω) − nΩ on stretches where the mode is not divergent.
      const auto gap = [&](double speed) {
        return std::sqrt(std::max(0.0, squared_at(k, speed))) - n * speed;
      };
      for (Eigen::Index i = 0; i < done; ++i) {
        if (squared(i, k) < 0.0) continue;
        const double a = diagram.speeds[i];
        const double ga = diagram.frequencies(i, k) - n * a;
        if (ga == 0.0) {  // on a sample: counted once, here
          diagram.crossings.push_back({k + 1, n, a, n * a});
          continue;
        }
        if (i + 1 == done || squared(i + 1, k) < 0.0) continue;
        const double b = diagram.speeds[i + 1];
        const double gb = diagram.frequencies(i + 1, k) - n * b;
        if (gb == 0.0 || (ga > 0.0) == (gb > 0.0)) continue;
        const RootBracketResult root = find_root_brent(gap, a, b, ga, gb, 1e-12 * std::max(1.0, b));
        diagram.crossings.push_back({k + 1, n, root.root, n * root.root});
      }
    }
  }
  return diagram;
}

}  // namespace rotorbeam
