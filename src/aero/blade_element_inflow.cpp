// The blade element with its inflow (blade_element.hpp): one final class per InflowKind,
// chosen once by make_blade_element, each with the workspace its solver keeps between the
// time loop's evaluations. None: every station on its own. Uniform: the disc's v_i by (D70)
// from the last solve's prediction (its memory, the loads' ∂/∂v_i and the lift's rates per
// station). BEMT: every station's φ by (D68) from its InflowStart.

#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "rotorbeam/aero/blade_element.hpp"

namespace rotorbeam {
namespace {

// No inflow: the sections sampled on the grid (D105), as every workspace below keeps them.
class PlainWorkspace final : public AeroWorkspace {
 public:
  PlainWorkspace(const AerodynamicModel& owner, Eigen::Index grid_size)
      : AeroWorkspace(owner, grid_size), sections(static_cast<std::size_t>(grid_size)) {}
  GridSections sections;
};

// Uniform inflow (D70): the solve's scratch and what it keeps for its prediction (D70a).
class UniformInflowWorkspace final : public AeroWorkspace {
 public:
  UniformInflowWorkspace(const AerodynamicModel& owner, Eigen::Index grid_size)
      : AeroWorkspace(owner, grid_size),
        sections(static_cast<std::size_t>(grid_size)),
        by_inflow(static_cast<std::size_t>(grid_size)),
        lift_rate_tangential(static_cast<std::size_t>(grid_size)),
        lift_rate_vertical(static_cast<std::size_t>(grid_size)) {}
  GridSections sections;
  std::vector<SectionLoads> by_inflow;  ///< ∂(ℓ, d, f_n)/∂v_i per station [N·s/m²]
  std::vector<double> lift_rate_tangential, lift_rate_vertical;  ///< W ∂ℓ/∂U [N·s/m]
  UniformInflowMemory memory;
};

// BEMT (D68), (D72): per station the last φ with its speeds and sensitivities.
class BemtWorkspace final : public AeroWorkspace {
 public:
  BemtWorkspace(const AerodynamicModel& owner, Eigen::Index grid_size)
      : AeroWorkspace(owner, grid_size),
        sections(static_cast<std::size_t>(grid_size)),
        starts(static_cast<std::size_t>(grid_size)) {}
  GridSections sections;
  std::vector<InflowStart> starts;
};

template <InflowKind kInflow>
class BladeElementWithInflow final : public BladeElementAerodynamics {
  static constexpr bool kBemt = kInflow == InflowKind::bem;
  static constexpr bool kUniform = kInflow == InflowKind::uniform;
  using Workspace =
      std::conditional_t<kBemt, BemtWorkspace,
                         std::conditional_t<kUniform, UniformInflowWorkspace, PlainWorkspace>>;

 public:
  BladeElementWithInflow(double air_density, double chord, double pitch, double hub_radius,
                         double length, std::shared_ptr<const Polar> polar,
                         const BladeElementOptions& options)
      : BladeElementAerodynamics(air_density, chord, pitch, hub_radius, length, std::move(polar),
                                 options) {}

  SectionLoads loads(double x, double tangential, double vertical) const override {
    InflowStart cold;
    return station_loads(x, tangential, vertical, cold);
  }
  SectionLoadDerivatives load_derivatives(double x, double tangential,
                                          double vertical) const override {
    InflowStart cold;
    return station_load_derivatives(x, tangential, vertical, cold);
  }
  SectionLoads station_loads(double x, double tangential, double vertical,
                             InflowStart& warm_start) const override {
    if constexpr (kBemt) {
      return bemt_station_loads(x, tangential, vertical, warm_start);
    } else {
      return plain_station_loads(x, tangential, vertical);
    }
  }
  SectionLoadDerivatives station_load_derivatives(double x, double tangential, double vertical,
                                                  InflowStart& warm_start) const override {
    if constexpr (kBemt) {
      return bemt_station_load_derivatives(x, tangential, vertical, warm_start);
    } else {
      return plain_station_load_derivatives(x, tangential, vertical);
    }
  }
  StationState station(double x, double tangential, double vertical) const override {
    if constexpr (kBemt) {
      return bemt_station(x, tangential, vertical);
    } else {
      return plain_station(x, tangential, vertical);
    }
  }
  void loads_on_grid(const Eigen::Ref<const Eigen::VectorXd>& stations,
                     const Eigen::Ref<const Eigen::VectorXd>& tangential,
                     const Eigen::Ref<const Eigen::VectorXd>& vertical, double inflow,
                     std::span<InflowStart> warm_starts,
                     std::span<SectionLoads> loads) const override {
    if constexpr (kBemt) {
      bemt_grid_loads(stations, tangential, vertical, inflow, warm_starts, loads);
    } else {
      plain_grid_loads(stations, tangential, vertical, inflow, loads);
    }
  }

  bool has_uniform_inflow() const override { return kUniform; }
  std::unique_ptr<AeroWorkspace> make_workspace(Eigen::Index grid_size) const override {
    return std::make_unique<Workspace>(*this, grid_size);
  }
  UniformInflow grid_loads(const GridSpeeds& speeds, AeroWorkspace& workspace,
                           std::span<SectionLoads> loads) const override {
    check_workspace(workspace, speeds, loads.size());
    // Made by make_workspace() above (check_workspace: this model's own).
    auto& ws = static_cast<Workspace&>(workspace);
    const GridSections* sampled = sampled_sections(speeds.stations, ws.sections);
    if constexpr (kUniform) {
      // From the last solve's prediction (its answer if the memory is empty); the solve
      // leaves the loads at v_i in `loads`.
      return uniform_inflow(speeds.stations, speeds.weights, speeds.tangential, speeds.vertical,
                            speeds.climb_rate, ws.memory.last.induced_velocity,
                            {loads, ws.by_inflow, ws.lift_rate_tangential, ws.lift_rate_vertical,
                             &ws.memory, sampled});
    } else if constexpr (kBemt) {
      bemt_grid_loads(speeds.stations, speeds.tangential, speeds.vertical, 0.0, ws.starts, loads,
                      sampled);
      return {};
    } else {
      plain_grid_loads(speeds.stations, speeds.tangential, speeds.vertical, 0.0, loads, sampled);
      return {};
    }
  }
  void grid_load_derivatives(const GridSpeeds& speeds, double inflow, AeroWorkspace& workspace,
                             std::span<SectionLoadDerivatives> derivatives) const override {
    check_workspace(workspace, speeds, derivatives.size());
    [[maybe_unused]] auto& ws = static_cast<Workspace&>(workspace);
    for (Eigen::Index g = 0; g < speeds.stations.size(); ++g) {
      const auto k = static_cast<std::size_t>(g);
      const double x = speeds.stations[g];
      const double vertical = speeds.vertical[g] + inflow;
      if constexpr (kBemt) {
        derivatives[k] =
            bemt_station_load_derivatives(x, speeds.tangential[g], vertical, ws.starts[k]);
      } else {
        derivatives[k] = plain_station_load_derivatives(x, speeds.tangential[g], vertical);
      }
    }
  }
};

}  // namespace

std::unique_ptr<BladeElementAerodynamics> make_blade_element(double air_density, double chord,
                                                             double pitch, double hub_radius,
                                                             double length,
                                                             std::shared_ptr<const Polar> polar,
                                                             const BladeElementOptions& options) {
  switch (options.inflow) {
    case InflowKind::none:
      return std::make_unique<BladeElementWithInflow<InflowKind::none>>(
          air_density, chord, pitch, hub_radius, length, std::move(polar), options);
    case InflowKind::uniform:
      return std::make_unique<BladeElementWithInflow<InflowKind::uniform>>(
          air_density, chord, pitch, hub_radius, length, std::move(polar), options);
    case InflowKind::bem:
      return std::make_unique<BladeElementWithInflow<InflowKind::bem>>(
          air_density, chord, pitch, hub_radius, length, std::move(polar), options);
  }
  throw std::invalid_argument("make_blade_element: not an InflowKind");
}

}  // namespace rotorbeam
