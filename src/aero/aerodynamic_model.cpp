#include "rotorbeam/aero/aerodynamic_model.hpp"

#include <stdexcept>

namespace rotorbeam {

std::unique_ptr<AeroWorkspace> AerodynamicModel::make_workspace(Eigen::Index grid_size) const {
  return std::make_unique<AeroWorkspace>(*this, grid_size);
}

void AerodynamicModel::check_workspace(const AeroWorkspace& workspace, const GridSpeeds& speeds,
                                       std::size_t outputs) const {
  if (&workspace.owner() != this) [[unlikely]] {
    throw std::invalid_argument(name() +
                                " air loads: the workspace was made by another model (each "
                                "model needs its own, from its make_workspace())");
  }
  const Eigen::Index size = speeds.stations.size();
  if (workspace.grid_size() != size || static_cast<Eigen::Index>(outputs) != size ||
      speeds.weights.size() != size || speeds.tangential.size() != size ||
      speeds.vertical.size() != size) [[unlikely]] {
    throw std::invalid_argument(name() + " air loads: the speeds, the output and the workspace " +
                                "are not all of the load grid's size");
  }
}

// Every station on its own, without inflow (the flat plate).
UniformInflow AerodynamicModel::grid_loads(const GridSpeeds& speeds, AeroWorkspace& workspace,
                                           std::span<SectionLoads> loads) const {
  check_workspace(workspace, speeds, loads.size());
  for (Eigen::Index g = 0; g < speeds.stations.size(); ++g) {
    loads[static_cast<std::size_t>(g)] =
        this->loads(speeds.stations[g], speeds.tangential[g], speeds.vertical[g]);
  }
  return {};
}

void AerodynamicModel::grid_load_derivatives(const GridSpeeds& speeds, double inflow,
                                             AeroWorkspace& workspace,
                                             std::span<SectionLoadDerivatives> derivatives) const {
  check_workspace(workspace, speeds, derivatives.size());
  for (Eigen::Index g = 0; g < speeds.stations.size(); ++g) {
    derivatives[static_cast<std::size_t>(g)] =
        load_derivatives(speeds.stations[g], speeds.tangential[g], speeds.vertical[g] + inflow);
  }
}

}  // namespace rotorbeam
