#pragma once
// What blade_element.cpp (one station) and blade_element_grid.cpp (the whole grid at once)
// share: the tip offset, the BEMT tolerance and how a station's error is reported.

#include <Eigen/Core>

#include "rotorbeam/aero/blade_element.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam::blade_element_detail {

/// A station closer to the tip than this fraction of R is solved just inside it: F = 0 at the
/// tip itself, and the BEMT loads tend to their limit like √(R − r) (bemt.hpp).
inline constexpr double kTipOffset = 1e-10;
/// The BEMT solves' tolerance on φ [rad].
inline constexpr double kBemtTolerance = 1e-13;

/// A RunError of the polar (an angle outside a table) or of the station's BEMT solve, with the
/// station x [m] and its radius [m] added (the simulation adds the time).
[[noreturn, gnu::cold, gnu::noinline]] void rethrow_at_station(const RunError& error, double x,
                                                               double radius);

/// Σ_g (R_t,g U_t,g + R_p,g U_p,g) [N] with the rates R_t = W ∂ℓ/∂U_t, R_p = W ∂ℓ/∂U_p
/// [N·s/m] kept in `buffers` and speeds U_t, U_p [m/s]: the lift's first-order change between
/// two evaluations is this sum at the new speeds less the one at the old (D70a). A vector
/// reduction (blade_element_grid.cpp): a sum carried from station to station would wait four
/// cycles per station on the addition.
double lift_rate_sum(const Eigen::Ref<const Eigen::VectorXd>& tangential,
                     const Eigen::Ref<const Eigen::VectorXd>& vertical,
                     const StationLoadBuffers& buffers);

}  // namespace rotorbeam::blade_element_detail
