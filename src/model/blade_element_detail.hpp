#pragma once
// What blade_element.cpp (one station) and blade_element_grid.cpp (the whole grid at once)
// share: the tip offset, the BEMT tolerance and how a station's error is reported.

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

}  // namespace rotorbeam::blade_element_detail
