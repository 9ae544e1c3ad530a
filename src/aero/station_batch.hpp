#pragma once
// The stations of the load grid evaluated together (the time loop's air loads,
// blade_element_grid.cpp), a chunk at a time, with the chunk's arrays on the stack: the loops
// over a chunk vectorize (vector_math.hpp). A station the vectorized loops cannot take (a
// rotor not turning forward there, an angle outside the polar, a Newton step not accepted,
// the vortex-ring state) goes to the one-station path, which gives the same answer and
// the same errors.

#include <cmath>
#include <cstdint>

#include "rotorbeam/aero/bemt.hpp"
#include "rotorbeam/aero/inflow_start.hpp"

namespace rotorbeam::station_batch {

/// Stations per chunk at most (the arrays' size on the stack, ≈ 16 KB in all). The loops run
/// over a chunk's stations rounded up to a multiple of kLanes, the padding repeating its last
/// station (whose results are ignored): every vector the loops fill is a full one, and a
/// chunk holds enough of them for the processor to overlap their long chains of divisions,
/// square roots and calls.
inline constexpr int kChunk = 64;
inline constexpr int kLanes = 4;  ///< doubles in an AVX2 vector
/// The loops' trip count for n stations: n rounded up to a multiple of kLanes.
constexpr int padded(int n) { return (n + kLanes - 1) / kLanes * kLanes; }

/// A linear section (polar.hpp's LinearPolar), inlined in the loops.
struct LinearSection {
  double lift_slope = 0.0;       ///< a [1/rad]
  double zero_lift_angle = 0.0;  ///< α_0 [rad]
  double drag0 = 0.0;            ///< c_d0 [-]
  double drag1 = 0.0;            ///< c_d1 [1/rad]
  double drag2 = 0.0;            ///< c_d2 [1/rad²]
};

/// The BEMT annuli of a chunk (bemt.hpp's BemtSection per station, tip loss at most).
struct BemtChunk {
  int size = 0;  ///< stations, 1 … kChunk; the arrays below have padded(size) entries
  const double* radius = nullptr;            ///< r_s [m], < rotor_radius
  const double* pitch = nullptr;             ///< θ [rad]
  const double* tangential_speed = nullptr;  ///< U_t [m/s]
  const double* climb_speed = nullptr;       ///< V_c [m/s]
  int num_blades = 1;                        ///< N_b [-]
  double rotor_radius = 0.0;                 ///< R [m]
  const double* chord = nullptr;             ///< c(x) [m], per station (the local solidity)
  double air_density = 0.0;                  ///< ρ_f [kg/m³] (> 0)
  bool tip_loss = true;                      ///< Prandtl's F_tip
  double angle_tolerance = 1e-13;            ///< [rad]
  LinearSection polar;
};

/// What solve_bemt_chunk found, per station of the chunk.
struct BemtChunkAnswer {
  /// 1 where the fast path's first Newton step was accepted, else 0 (a flag as wide as a
  /// double: a bool array would set the loops' vector length to 32 lanes)
  std::int64_t accepted[kChunk];
  double inflow_angle[kChunk];  ///< φ [rad] (accepted stations only), else x₀ + δ₀
  /// 1 where the step was not accepted but the one-station solve may go on from it (`state`),
  /// else 0
  std::int64_t continues[kChunk];
  /// Where the Newton iteration stands (bemt.hpp's BemtNewtonState, field by field: the
  /// vectorized loop stores arrays): x₀ [rad], ∂G/∂φ there, the curvature so far [1/rad]
  double evaluation_angle[kChunk], slope[kChunk], curvature[kChunk];
  BemtNewtonState state(int i) const {
    return {inflow_angle[i], evaluation_angle[i], slope[i], curvature[i],
            std::abs(inflow_angle[i] - evaluation_angle[i])};
  }
  /// One blade's loads per unit length at φ (D65)–(D66): f_z along +e_z, f_t along −e_t [N/m]
  double thrust_per_length[kChunk];
  double in_plane_force_per_length[kChunk];
};

/// The first step of solve_bemt_inflow_angle's fast path (bemt.hpp) at every station of the
/// chunk at once: the prediction from starts[i], one Newton step, its acceptance by the error
/// bound (bemt_acceptance.hpp). Where it is accepted, starts[i] is updated as that solve would
/// and φ with the loads there (the section values carried to it) is returned; elsewhere starts[i]
/// is left untouched for the one-station solve. Stations with root loss do not come here. `starts`
/// has chunk.size entries.
void solve_bemt_chunk(const BemtChunk& chunk, InflowStart* starts, BemtChunkAnswer& answer);

}  // namespace rotorbeam::station_batch
