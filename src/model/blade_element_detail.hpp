#pragma once
// What blade_element.cpp (one station) and blade_element_grid.cpp (the whole grid at once)
// share: the tip offset, the BEMT tolerance and how a station's error is reported.

#include <Eigen/Core>

#include "rotorbeam/errors.hpp"
#include "rotorbeam/model/aerodynamics.hpp"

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

/// Σ_g W_g (∂ℓ/∂U_t ΔU_t,g + ∂ℓ/∂U_p ΔU_p,g) of (D70a) [N/m], the speeds' changes since the
/// ones kept in `buffers` (with the kept ∂ℓ/∂U_t and ∂ℓ/∂v_i = ∂ℓ/∂U_p), which it replaces with
/// these U_t, U_p [m/s]. A vector reduction (blade_element_grid.cpp): a sum carried from
/// station to station would wait four cycles per station on the addition.
double lift_change_since_kept(const Eigen::Ref<const Eigen::VectorXd>& weights,
                              const Eigen::Ref<const Eigen::VectorXd>& tangential,
                              const Eigen::Ref<const Eigen::VectorXd>& vertical,
                              StationLoadBuffers buffers);

}  // namespace rotorbeam::blade_element_detail
