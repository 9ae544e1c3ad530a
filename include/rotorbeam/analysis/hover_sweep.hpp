#pragma once
// A sweep of the collective pitch with the hub held (docs/model.md (D73)), the computation of
// `rotorbeam hover` and rotorbeam.hover: at each pitch the hover speed (D17), the operating
// point at the given spin rate (or that hover speed) and climb speed, and the steady climb
// rate at that spin rate. Physics only: the CLI writes the files, the binding converts.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "rotorbeam/analysis/hover.hpp"
#include "rotorbeam/model/discretization.hpp"

namespace rotorbeam {

struct HoverSweepOptions {
  std::vector<double> pitches_deg;         ///< collective pitch α of each point [deg], |α| < 90
  std::optional<double> angular_velocity;  ///< ω [rad/s] at every pitch; unset: its hover speed
  double climb_speed = 0.0;                ///< V_c [m/s]
};

/// One pitch of the sweep.
struct HoverSweepPoint {
  double pitch_deg = 0.0;               ///< α [deg], as given
  double angular_velocity = 0.0;        ///< ω the point is evaluated at [rad/s]
  double hover_angular_velocity = 0.0;  ///< ω at which T = m g (D17); NaN if none [rad/s]
  double steady_climb_rate = 0.0;       ///< V_c at which T = m g at ω; NaN if none [m/s]
  HoverPoint performance;               ///< thrust, power, … and the spanwise inflow at ω, V_c
};

class HoverSweep {
 public:
  /// Checks the options (InputError: an empty list, |α| ≥ 90°, a non-finite V_c, ω ≤ 0 or
  /// not finite, no air) and builds every pitch's model (and so checks it) before any work.
  HoverSweep(const Parameters& parameters, const DiscretizationOptions& discretization,
             HoverSweepOptions options);

  std::size_t size() const { return systems_.size(); }
  const HoverSweepOptions& options() const { return options_; }
  /// The model of pitch `index` (its method and aerodynamics name the sweep's).
  const HubBeamSystem& system(std::size_t index) const { return *systems_[index]; }

  /// The point of pitch `index`; RunError when no ω is given and no spin rate lifts the weight.
  HoverSweepPoint evaluate(std::size_t index) const;

  /// Every point in order. `progress(done, total)` is called before each pitch; a set
  /// `*stop_requested` ends the sweep between pitches (fewer points than size()).
  std::vector<HoverSweepPoint> run(
      const std::atomic<bool>* stop_requested = nullptr,
      const std::function<void(std::size_t, std::size_t)>& progress = {}) const;

 private:
  HoverSweepOptions options_;
  std::vector<std::unique_ptr<HubBeamSystem>> systems_;
};

}  // namespace rotorbeam
