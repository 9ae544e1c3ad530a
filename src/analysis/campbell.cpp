#include "rotorbeam/analysis/campbell.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/format.hpp"
#include "rotorbeam/aero/root_finding.hpp"
#include "rotorbeam/analysis/mode_tracking.hpp"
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
  const int size = solver.size();
  // Followed by shape (D110): the kept modes and a few above them, so that a mode that
  // comes down from above can take a kept mode's place in the ascending order.
  const int tracked = std::min(size, modes + std::max(2, modes));
  const int candidates = std::min(size, tracked + 2);
  const Eigen::VectorXd& mass = system.beam_mass_diagonal();
  const std::vector<BeamField> fields = beam_fields(system);
  const auto count = static_cast<Eigen::Index>(options.speeds.size());
  CampbellDiagram diagram;
  for (const BeamField& field : fields) diagram.fields.push_back(field.name);
  Eigen::MatrixXd squared(count, modes);
  Eigen::MatrixXd tracking_mac = Eigen::MatrixXd::Ones(count, modes);
  std::vector<Eigen::MatrixXd> participation(fields.size(), Eigen::MatrixXd(count, modes));
  std::vector<Eigen::MatrixXd> sample_shapes;  // n × tracked at each speed, in tracked order
  Eigen::Index done = 0;
  for (; done < count; ++done) {
    if (options.stop_requested != nullptr && options.stop_requested->load()) {
      diagram.interrupted = true;
      break;
    }
    const RotatingModes& at = solver.modes(options.speeds[done]);
    Eigen::MatrixXd shapes(size, tracked);
    Eigen::VectorXd squared_tracked(tracked);
    if (done == 0) {
      shapes = at.shapes.leftCols(tracked);
      squared_tracked = at.squared_frequencies.head(tracked);
      const std::vector<ModeLabel> labels = label_modes(shapes, mass, fields);
      diagram.labels.assign(labels.begin(), labels.begin() + modes);
    } else {
      const Eigen::MatrixXd mac =
          modal_assurance(sample_shapes.back(), at.shapes.leftCols(candidates), mass);
      const std::vector<int> match = match_modes(mac);
      for (int k = 0; k < tracked; ++k) {
        const int j = match[static_cast<std::size_t>(k)];
        shapes.col(k) = at.shapes.col(j);
        squared_tracked[k] = at.squared_frequencies[j];
        if (k < modes) tracking_mac(done, k) = mac(k, j);
      }
    }
    squared.row(done) = squared_tracked.head(modes).transpose();
    for (int k = 0; k < modes; ++k) {
      const Eigen::VectorXd share = field_participation(shapes.col(k), mass, fields);
      for (std::size_t f = 0; f < fields.size(); ++f)
        participation[f](done, k) = share[static_cast<Eigen::Index>(f)];
    }
    sample_shapes.push_back(std::move(shapes));
    if (options.progress) options.progress(done + 1, options.speeds.size());
  }
  diagram.speeds = Eigen::Map<const Eigen::VectorXd>(options.speeds.data(), done);
  squared.conservativeResize(done, modes);
  tracking_mac.conservativeResize(done, modes);
  diagram.tracking_mac = tracking_mac;
  for (Eigen::MatrixXd& share : participation) share.conservativeResize(done, modes);
  diagram.participation = std::move(participation);
  diagram.frequencies =
      squared.unaryExpr([](double w2) { return w2 >= 0.0 ? std::sqrt(w2) : std::nan(""); });

  // Refine between samples on the model itself: ω_k(Ω) is smooth in Ω. Between samples i and
  // i + 1 the mode is the one whose shape is closest to its shape at sample i.
  Eigen::Index interval = 0;
  const auto squared_at = [&](int mode, double speed) {
    const RotatingModes& at = solver.modes(speed);
    const Eigen::MatrixXd mac =
        modal_assurance(sample_shapes[static_cast<std::size_t>(interval)].col(mode),
                        at.shapes.leftCols(candidates), mass);
    Eigen::Index closest = 0;
    mac.row(0).maxCoeff(&closest);
    return at.squared_frequencies[closest];
  };
  for (int k = 0; k < modes; ++k) {
    for (Eigen::Index i = 0; i + 1 < done; ++i) {
      interval = i;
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
        interval = i;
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
