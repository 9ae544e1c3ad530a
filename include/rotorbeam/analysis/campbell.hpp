#pragma once
// The Campbell diagram (docs/model.md (D63)): the rotating beam's frequencies against the hub
// speed, each mode followed by its shape and named by its field (D110), with the speeds where a
// mode crosses a per-revolution line ω = nΩ (1P, 2P, …) and where a mode diverges (ω² = 0; only
// without centrifugal stiffening). Crossings are roots of ω_k(Ω) − nΩ found between the samples by
// a bracketed root find on the model itself, not read off the grid.

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <vector>

#include "rotorbeam/analysis/mode_tracking.hpp"
#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

struct CampbellOptions {
  std::vector<double> speeds;  ///< hub speeds Ω [rad/s], ascending, ≥ 0
  int num_modes = 3;           ///< beam modes to keep, 1 … the model's coordinates
  int max_harmonic = 6;        ///< per-revolution lines 1P … max_harmonic P
  const std::atomic<bool>* stop_requested = nullptr;  ///< checked between speeds
  /// Called after each speed with (speeds done, speeds in all), e.g. a progress display.
  std::function<void(std::size_t, std::size_t)> progress;
  void validate(int model_size) const;  ///< InputError naming the option
};

struct CampbellCrossing {
  int mode = 0;            ///< 1 = the lowest
  int harmonic = 0;        ///< n of the line ω = nΩ
  double speed = 0.0;      ///< Ω [rad/s]
  double frequency = 0.0;  ///< ω = nΩ there [rad/s]
};

struct CampbellDivergence {
  int mode = 0;        ///< 1 = the lowest
  double speed = 0.0;  ///< Ω [rad/s] at which ω_k² falls through 0
};

struct CampbellDiagram {
  Eigen::VectorXd speeds;  ///< [rad/s]
  /// speeds × modes [rad/s]; NaN where a mode is divergent. Column k is one mode followed by
  /// its shape (D110), labels[k]; at the first speed the columns are in ascending order.
  Eigen::MatrixXd frequencies;
  std::vector<ModeLabel> labels;    ///< per column: dominant field and rank at the first speed
  std::vector<std::string> fields;  ///< the beam's bending fields (beam_fields)
  /// Per field, speeds × modes: that field's share of the mode's kinetic energy [-].
  std::vector<Eigen::MatrixXd> participation;
  /// speeds × modes: the MAC of each mode's shape with its shape at the previous speed (1 at
  /// the first); a low value says the grid is too coarse to follow the mode [-].
  Eigen::MatrixXd tracking_mac;
  std::vector<CampbellCrossing> crossings;  ///< by mode, then harmonic, then speed
  std::vector<CampbellDivergence> divergences;
  bool interrupted =
      false;  ///< stopped by stop_requested: rows after the last speed done are absent
};

CampbellDiagram campbell_diagram(const HubBeamSystem& system, const CampbellOptions& options);

}  // namespace rotorbeam
