// The blade element at every station of the load grid at once (the time loop): the loads
// with no or uniform inflow (D65)–(D66), the uniform inflow's thrust pass (D70) and the BEMT
// fast path (D72, bemt_batch.cpp), as loops over chunks of stations that GCC vectorizes
// (station_batch.hpp, vector_math.hpp). Only the linear polar is inlined; another polar, the
// test-only φ = 0, and any station the loops do not take go through the one-station code of
// blade_element.cpp, which gives the same answer to round-off and the same errors.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "aero/blade_element_detail.hpp"
#include "aero/station_batch.hpp"
#include "aero/vector_math.hpp"
#include "rotorbeam/aero/blade_element.hpp"
#include "rotorbeam/errors.hpp"

namespace rotorbeam {
namespace {

using blade_element_detail::kBemtTolerance;
using blade_element_detail::rethrow_at_station;
using station_batch::kChunk;
using station_batch::LinearSection;

// What the element's loops need besides the speeds and the sections (ChunkSpeeds).
struct ElementConstants {
  double half_density = 0.0;                ///< ½ρ_f [kg/m³]
  double cos_pitch = 1.0, sin_pitch = 0.0;  ///< of the root's pitch α (f_n, (D15))
  LinearSection polar;
};
ElementConstants make_element_constants(double air_density, double sin_pitch, double cos_pitch,
                                        const LinearPolar& polar) {
  ElementConstants e;
  e.half_density = 0.5 * air_density;
  e.cos_pitch = cos_pitch;
  e.sin_pitch = sin_pitch;
  e.polar = {polar.lift_curve_slope(), polar.zero_lift_angle(), polar.drag_constant(),
             polar.drag_linear(), polar.drag_quadratic()};
  return e;
}

// One chunk's loads (and with kByWind their ∂/∂w) at w = U_p + v_i: element() of
// blade_element.cpp for U_t > 0, φ = atan(w/U_t), W = √(U_t² + w²). `fine` is false where the
// one-station code must take the station (U_t ≤ 0, W out of range, a non-finite angle).
struct ElementChunk {
  double lift[kChunk], drag[kChunk], normal[kChunk];
  double lift_by_wind[kChunk], drag_by_wind[kChunk], normal_by_wind[kChunk];
  double lift_by_tangential[kChunk];  // ∂ℓ/∂U_t [N·s/m²] (the uniform inflow's predictor)
  std::int64_t fine[kChunk];          // as wide as a double (station_batch.hpp)
};
// The chunk's stations x [m], speeds U_t and w [m/s], `lanes` of each (padded), and their
// sections (sample_sections): chord c(x) [m], pitch α + α_tw(x) [rad].
struct ChunkSpeeds {
  int lanes = 0;  ///< padded(stations)
  double x[kChunk], tangential[kChunk], wind[kChunk];
  double chord[kChunk], pitch[kChunk];
};
// Stations [begin, begin + n) of the grid into `c`, w = U_p + v_i, padded with the last; the
// sections from `sampled` when given (else the caller samples them).
void gather(const Eigen::Ref<const Eigen::VectorXd>& stations,
            const Eigen::Ref<const Eigen::VectorXd>& tangential,
            const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow, Eigen::Index begin,
            int n, const GridSections* sampled, ChunkSpeeds& c) {
  c.lanes = station_batch::padded(n);
  for (int i = 0; i < c.lanes; ++i) {
    const Eigen::Index g = begin + std::min(i, n - 1);
    c.x[i] = stations[g];
    c.tangential[i] = tangential[g];
    c.wind[i] = vertical[g] + inflow;
  }
  if (sampled) {
    for (int i = 0; i < c.lanes; ++i) {
      const auto g = static_cast<std::size_t>(begin + std::min(i, n - 1));
      c.chord[i] = sampled->chord[g];
      c.pitch[i] = sampled->pitch[g];
    }
  }
}

template <bool kByWind>
void element_chunk(const ElementConstants& e, const ChunkSpeeds& c, ElementChunk& out) {
  const double* tangential = c.tangential;
  const double* wind = c.wind;
  const int lanes = c.lanes;
  double phi[kChunk];
#pragma omp simd
  for (int i = 0; i < lanes; ++i) phi[i] = wind[i] / tangential[i];
#pragma omp simd
  for (int i = 0; i < lanes; ++i) phi[i] = std::atan(phi[i]);
  const LinearSection& p = e.polar;
#pragma omp simd
  for (int i = 0; i < lanes; ++i) {
    const double u = tangential[i], w = wind[i];
    const double speed2 = u * u + w * w;
    const double speed = std::sqrt(speed2);              // W [m/s]
    const double alpha = c.pitch[i] - phi[i];            // section_pitch(x) − φ
    const double dynamic = e.half_density * c.chord[i];  // ½ρ_f c(x) [kg/m²]
    const double lift = p.lift_slope * (alpha - p.zero_lift_angle);
    const double drag = p.drag0 + (p.drag1 + p.drag2 * alpha) * alpha;
    const double z = lift * u - drag * w;
    const double t = lift * w + drag * u;
    out.lift[i] = dynamic * speed * z;
    out.drag[i] = dynamic * speed * t;
    out.normal[i] = out.lift[i] * e.cos_pitch + out.drag[i] * e.sin_pitch;
    out.fine[i] = (u > 0.0) & (speed > 1e-150) & (speed < 1e150) &
                  (std::abs(alpha) < std::numeric_limits<double>::infinity());
    if constexpr (kByWind) {
      // ∂W/∂w = w/W, ∂α_e/∂w = −U_t/W² (element_by_wind). One division for the four
      // quotients, 1/W², which runs beside the square root (1/W = W/W² then waits for one
      // multiplication, not for a division after the root); where the station is `fine`,
      // 1/W² neither under- nor overflows.
      const double drag_slope = p.drag1 + 2.0 * p.drag2 * alpha;
      const double by_speed2 = 1.0 / speed2, by_speed = speed * by_speed2;
      const double w_p = w * by_speed, alpha_p = -u * by_speed2;
      out.lift_by_wind[i] =
          dynamic * (w_p * z + speed * ((p.lift_slope * u - drag_slope * w) * alpha_p - drag));
      out.drag_by_wind[i] =
          dynamic * (w_p * t + speed * ((p.lift_slope * w + drag_slope * u) * alpha_p + lift));
      out.normal_by_wind[i] = out.lift_by_wind[i] * e.cos_pitch + out.drag_by_wind[i] * e.sin_pitch;
      // ∂W/∂U_t = U_t/W, ∂α_e/∂U_t = w/W².
      out.lift_by_tangential[i] =
          dynamic * (u * by_speed * z +
                     speed * (lift + (p.lift_slope * u - drag_slope * w) * (w * by_speed2)));
    }
  }
}

}  // namespace

// section_geometry's chord and pitch at every lane. Without sections the expressions of
// section_geometry (the same bits); with them, the interval found by walking from the last
// lane's (the grid's stations increase, so this is O(1) per station) and checked both ways.
void BladeElementAerodynamics::sample_sections(const double* x, int lanes, double* chord,
                                               double* pitch) const {
  const SpanwiseSections& s = options_.sections;
  if (s.empty()) {
    for (int i = 0; i < lanes; ++i) {
      chord[i] = chord_;
      pitch[i] = pitch_ + options_.twist * x[i] / length_;
    }
    return;
  }
  const double* f = s.span_fraction.data();
  const std::size_t last = s.size() - 2;  // the last interval
  std::size_t k = 0;
  for (int i = 0; i < lanes; ++i) {
    const double span = std::clamp(x[i] / length_, 0.0, 1.0);
    while (k > 0 && span < f[k]) --k;
    while (k < last && span >= f[k + 1]) ++k;
    const double w = (span - f[k]) / (f[k + 1] - f[k]);
    chord[i] = s.chord[k] + w * (s.chord[k + 1] - s.chord[k]);
    pitch[i] = pitch_ + (s.twist[k] + w * (s.twist[k + 1] - s.twist[k]));
  }
}

const GridSections* BladeElementAerodynamics::sampled_sections(
    const Eigen::Ref<const Eigen::VectorXd>& stations, GridSections& kept) const {
  if (options_.sections.empty()) return nullptr;
  const auto size = static_cast<std::size_t>(stations.size());
  if (kept.stations.size() != size || kept.chord.size() != size || kept.pitch.size() != size) {
    return nullptr;  // not this grid's room: sampled per pass (no allocation)
  }
  bool same = true;
  for (std::size_t g = 0; g < size; ++g) {
    same &= kept.stations[g] == stations[static_cast<Eigen::Index>(g)];
  }
  if (!same) {
    for (std::size_t g = 0; g < size; ++g) {
      kept.stations[g] = stations[static_cast<Eigen::Index>(g)];
    }
    sample_sections(kept.stations.data(), static_cast<int>(size), kept.chord.data(),
                    kept.pitch.data());
  }
  return &kept;
}

double blade_element_detail::lift_rate_sum(const Eigen::Ref<const Eigen::VectorXd>& tangential,
                                           const Eigen::Ref<const Eigen::VectorXd>& vertical,
                                           const StationLoadBuffers& buffers) {
  const auto size = static_cast<int>(tangential.size());
  const double* u = tangential.data();
  const double* p = vertical.data();
  const double* by_u = buffers.lift_rate_tangential.data();
  const double* by_p = buffers.lift_rate_vertical.data();
  double sum = 0.0;
#pragma omp simd reduction(+ : sum)
  for (int g = 0; g < size; ++g) sum += by_u[g] * u[g] + by_p[g] * p[g];
  return sum;
}

void BladeElementAerodynamics::plain_grid_loads(const Eigen::Ref<const Eigen::VectorXd>& stations,
                                                const Eigen::Ref<const Eigen::VectorXd>& tangential,
                                                const Eigen::Ref<const Eigen::VectorXd>& vertical,
                                                double inflow, std::span<SectionLoads> loads,
                                                const GridSections* sampled) const {
  const auto size = static_cast<int>(stations.size());
  if (!grid_vectorized_) {
    for (int g = 0; g < size; ++g) {
      loads[static_cast<std::size_t>(g)] =
          plain_station_loads(stations[g], tangential[g], vertical[g] + inflow);
    }
    return;
  }
  const ElementConstants e =
      make_element_constants(air_density_, sin_pitch_, cos_pitch_, *linear_polar_);
  for (int begin = 0; begin < size; begin += kChunk) {
    const int n = std::min(kChunk, size - begin);
    ChunkSpeeds c;
    gather(stations, tangential, vertical, inflow, begin, n, sampled, c);
    if (!sampled) sample_sections(c.x, c.lanes, c.chord, c.pitch);
    ElementChunk out;
    element_chunk<false>(e, c, out);
    for (int i = 0; i < n; ++i) {
      const auto g = static_cast<std::size_t>(begin + i);
      loads[g] = out.fine[i] ? SectionLoads{out.lift[i], out.drag[i], out.normal[i]}
                             : plain_station_loads(c.x[i], c.tangential[i], c.wind[i]);
    }
  }
}

void BladeElementAerodynamics::bemt_grid_loads(const Eigen::Ref<const Eigen::VectorXd>& stations,
                                               const Eigen::Ref<const Eigen::VectorXd>& tangential,
                                               const Eigen::Ref<const Eigen::VectorXd>& vertical,
                                               double inflow, std::span<InflowStart> warm_starts,
                                               std::span<SectionLoads> loads,
                                               const GridSections* sampled) const {
  const auto size = static_cast<int>(stations.size());
  if (!grid_vectorized_) {
    for (int g = 0; g < size; ++g) {
      const auto k = static_cast<std::size_t>(g);
      loads[k] =
          bemt_station_loads(stations[g], tangential[g], vertical[g] + inflow, warm_starts[k]);
    }
    return;
  }
  const ElementConstants e =
      make_element_constants(air_density_, sin_pitch_, cos_pitch_, *linear_polar_);
  for (int begin = 0; begin < size; begin += kChunk) {
    const int n = std::min(kChunk, size - begin);
    ChunkSpeeds c;
    gather(stations, tangential, vertical, inflow, begin, n, sampled, c);
    if (!sampled) sample_sections(c.x, c.lanes, c.chord, c.pitch);
    // BEMT (D68): the annuli of bemt_section(), solved together, with their loads at φ.
    // r_s as bemt_section() makes it, inline (calling it per station costs 40–60 ns of the
    // ≈ 600 ns call); θ and the local chord c(x) from sample_sections.
    const double tip_radius = rotor_radius() * (1.0 - blade_element_detail::kTipOffset);
    double radius[kChunk];
    for (int i = 0; i < c.lanes; ++i) radius[i] = std::min(hub_radius_ + c.x[i], tip_radius);
    station_batch::BemtChunk chunk;
    chunk.size = n;
    chunk.radius = radius;
    chunk.pitch = c.pitch;
    chunk.tangential_speed = c.tangential;
    chunk.climb_speed = c.wind;
    chunk.num_blades = options_.num_blades;
    chunk.rotor_radius = rotor_radius();
    chunk.chord = c.chord;
    chunk.air_density = air_density_;
    chunk.tip_loss = options_.tip_loss;
    chunk.angle_tolerance = kBemtTolerance;
    chunk.polar = e.polar;
    station_batch::BemtChunkAnswer answer;
    station_batch::solve_bemt_chunk(chunk, warm_starts.data() + begin, answer);
    for (int i = 0; i < n; ++i) {
      if (!answer.accepted[i]) {
        const BemtNewtonState state = answer.state(i);
        const auto g = static_cast<std::size_t>(begin + i);
        loads[g] = bemt_station_loads(c.x[i], c.tangential[i], c.wind[i], warm_starts[g],
                                      answer.continues[i] ? &state : nullptr);
        continue;
      }
      SectionLoads& l = loads[static_cast<std::size_t>(begin + i)];
      l.lift = answer.thrust_per_length[i];
      l.drag = answer.in_plane_force_per_length[i];
      l.normal = l.lift * e.cos_pitch + l.drag * e.sin_pitch;
    }
  }
}

double BladeElementAerodynamics::thrust_pass(const Eigen::Ref<const Eigen::VectorXd>& stations,
                                             const Eigen::Ref<const Eigen::VectorXd>& weights,
                                             const Eigen::Ref<const Eigen::VectorXd>& tangential,
                                             const Eigen::Ref<const Eigen::VectorXd>& vertical,
                                             double inflow, StationLoadBuffers buffers,
                                             double& slope) const {
  const Eigen::Index size = stations.size();
  const bool keep = buffers.loads.size() >= static_cast<std::size_t>(size) &&
                    buffers.by_inflow.size() >= static_cast<std::size_t>(size);
  const bool rates_kept = buffers.lift_rate_tangential.size() >= static_cast<std::size_t>(size) &&
                          buffers.lift_rate_vertical.size() >= static_cast<std::size_t>(size);
  double total = 0.0, by_inflow = 0.0;
  // A station of the one-station code: no prediction from U_t (its rate 0).
  const auto add = [&](Eigen::Index g, const SectionLoads& l, const SectionLoads& by_wind) {
    const auto k = static_cast<std::size_t>(g);
    total += weights[g] * l.lift;
    by_inflow += weights[g] * by_wind.lift;
    if (keep) {
      buffers.loads[k] = l;
      buffers.by_inflow[k] = by_wind;
    }
    if (rates_kept) {
      buffers.lift_rate_tangential[k] = 0.0;
      buffers.lift_rate_vertical[k] = weights[g] * by_wind.lift;
    }
  };
  const auto one_station = [&](Eigen::Index g) {
    SectionLoads by_wind;
    try {
      add(g,
          element_by_wind(section_geometry(stations[g]), tangential[g], vertical[g] + inflow,
                          by_wind),
          by_wind);
    } catch (const RunError& error) {
      rethrow_at_station(error, stations[g], hub_radius_ + stations[g]);
    }
  };
  if (!grid_vectorized_) {
    for (Eigen::Index g = 0; g < size; ++g) one_station(g);
  } else {
    const ElementConstants e =
        make_element_constants(air_density_, sin_pitch_, cos_pitch_, *linear_polar_);
    for (Eigen::Index begin = 0; begin < size; begin += kChunk) {
      const int n = static_cast<int>(std::min<Eigen::Index>(kChunk, size - begin));
      ChunkSpeeds c;
      gather(stations, tangential, vertical, inflow, begin, n, buffers.sections, c);
      if (!buffers.sections) sample_sections(c.x, c.lanes, c.chord, c.pitch);
      ElementChunk out;
      element_chunk<true>(e, c, out);
      std::int64_t all_fine = 1;
#pragma omp simd reduction(& : all_fine)
      for (int i = 0; i < n; ++i) all_fine &= out.fine[i];
      if (all_fine == 0) {
        for (int i = 0; i < n; ++i) {
          if (!out.fine[i]) {
            one_station(begin + i);
            continue;
          }
          add(begin + i, {out.lift[i], out.drag[i], out.normal[i]},
              {out.lift_by_wind[i], out.drag_by_wind[i], out.normal_by_wind[i]});
          if (rates_kept) {
            buffers.lift_rate_tangential[static_cast<std::size_t>(begin + i)] =
                weights[begin + i] * out.lift_by_tangential[i];
          }
        }
        continue;
      }
      // The sums in registers (add() would carry them through memory).
      double chunk_total = 0.0, chunk_by_inflow = 0.0;
      for (int i = 0; i < n; ++i) {
        chunk_total += weights[begin + i] * out.lift[i];
        chunk_by_inflow += weights[begin + i] * out.lift_by_wind[i];
      }
      total += chunk_total;
      by_inflow += chunk_by_inflow;
      if (keep) {
        SectionLoads* loads = buffers.loads.data() + begin;
        SectionLoads* by_inflow_out = buffers.by_inflow.data() + begin;
#pragma omp simd
        for (int i = 0; i < n; ++i) {
          loads[i] = {out.lift[i], out.drag[i], out.normal[i]};
          by_inflow_out[i] = {out.lift_by_wind[i], out.drag_by_wind[i], out.normal_by_wind[i]};
        }
      }
      if (rates_kept) {
        const double* w = weights.data() + begin;
        double* by_u = buffers.lift_rate_tangential.data() + begin;
        double* by_p = buffers.lift_rate_vertical.data() + begin;
#pragma omp simd
        for (int i = 0; i < n; ++i) {
          by_u[i] = w[i] * out.lift_by_tangential[i];
          by_p[i] = w[i] * out.lift_by_wind[i];
        }
      }
    }
  }
  slope = options_.num_blades * by_inflow;
  return options_.num_blades * total;
}

}  // namespace rotorbeam
