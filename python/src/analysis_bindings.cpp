// The analyses of analysis/: frequencies at speed, the Campbell diagram, the linearization
// about the hover trim, hover/climb performance. Results as dicts of NumPy arrays and the JSON
// of the CLI's files (io/analysis_files.hpp) for the lists.
#include <pybind11/complex.h>

#include <cmath>
#include <numbers>

#include "bindings.hpp"
#include "rotorbeam/analysis/campbell.hpp"
#include "rotorbeam/analysis/hover_sweep.hpp"
#include "rotorbeam/analysis/linearization.hpp"
#include "rotorbeam/analysis/rotating_frequencies.hpp"
#include "rotorbeam/config/config.hpp"
#include "rotorbeam/errors.hpp"
#include "rotorbeam/io/analysis_files.hpp"
#include "rotorbeam/model/discretization.hpp"

namespace rotorbeam::python {

namespace {

// Every eigenvalue: the modes list one of each complex-conjugate pair (Im λ > 0), followed
// here by its conjugate.
py::array_t<std::complex<double>> eigenvalues(const std::vector<LinearMode>& modes) {
  std::vector<std::complex<double>> all;
  for (const LinearMode& mode : modes) {
    all.push_back(mode.eigenvalue);
    if (mode.eigenvalue.imag() != 0.0) all.push_back(std::conj(mode.eigenvalue));
  }
  return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(all.size()), all.data());
}

// modes(config, speeds or None): {"method", "omega": speeds × modes (or modes), "speeds"}.
py::dict modes(const RunConfig& config, const std::optional<std::vector<double>>& speeds) {
  const std::unique_ptr<HubBeamSystem> system =
      make_discretization(config.parameters, config.discretization);
  py::dict out;
  out["method"] = to_string(system->method());
  out["centrifugal_stiffening"] = config.parameters.centrifugal_stiffening;
  if (!speeds) {
    out["omega"] = Eigen::VectorXd(system->natural_frequencies());
    return out;
  }
  for (double speed : *speeds) {
    if (!std::isfinite(speed) || speed < 0.0) {
      throw InputError("speed = " + std::to_string(speed) +
                       ": a hub speed must be finite and >= 0 [rad/s]");
    }
  }
  Eigen::MatrixXd omega;
  {
    py::gil_scoped_release release;
    RotatingFrequencies solver(*system);
    omega.resize(static_cast<Eigen::Index>(speeds->size()), solver.size());
    for (std::size_t i = 0; i < speeds->size(); ++i)
      omega.row(static_cast<Eigen::Index>(i)) = solver.frequencies((*speeds)[i]).transpose();
  }
  out["omega"] = omega;
  return out;
}

py::dict campbell(const RunConfig& config, const std::vector<double>& speeds, int num_modes,
                  int max_harmonic, bool catch_sigint) {
  const std::unique_ptr<HubBeamSystem> system =
      make_discretization(config.parameters, config.discretization);
  CampbellOptions options;
  options.speeds = speeds;
  options.num_modes = num_modes;
  options.max_harmonic = max_harmonic;
  options.validate(system->num_beam_coordinates());
  std::atomic<bool> stop{false};
  options.stop_requested = &stop;
  CampbellDiagram diagram;
  {
    SigintGuard guard(&stop, catch_sigint);
    py::gil_scoped_release release;
    diagram = campbell_diagram(*system, options);
  }
  py::dict out = to_python(to_json(diagram)).cast<py::dict>();
  out["speeds"] = diagram.speeds;
  out["omega"] = diagram.frequencies;
  out["method"] = to_string(system->method());
  out["centrifugal_stiffening"] = config.parameters.centrifugal_stiffening;
  return out;
}

py::dict linearization(const RunConfig& config, double speed) {
  if (!std::isfinite(speed) || speed < 0.0) {
    throw InputError("speed = " + std::to_string(speed) + ": must be finite and >= 0 [rad/s]");
  }
  const std::unique_ptr<HubBeamSystem> plant =
      make_discretization(config.parameters, config.discretization);
  Linearization lin;
  {
    py::gil_scoped_release release;
    // As `rotorbeam linearize`: the closed loop uses the [control] weights whatever mode says.
    lin = linearize(*plant, speed, &config.control);
  }
  py::dict out;
  out["method"] = to_string(plant->method());
  out["speed"] = lin.speed;
  out["A"] = lin.A;
  out["B"] = lin.B;
  out["state"] = Eigen::VectorXd(lin.state);
  out["input"] = Eigen::VectorXd(lin.input);
  out["trim"] = py::dict(py::arg("torque") = lin.trim.torque, py::arg("force") = lin.trim.force,
                         py::arg("hub_acceleration") = lin.trim.hub_acceleration,
                         py::arg("beam_coordinates") = Eigen::VectorXd(lin.trim.beam_coordinates));
  out["eigenvalues"] = eigenvalues(lin.open_loop);
  out["open_loop"] = to_python(to_json(lin.open_loop));
  out["gain"] = lin.gain;
  out["closed_loop_eigenvalues"] = eigenvalues(lin.closed_loop);
  out["closed_loop"] = to_python(to_json(lin.closed_loop));
  return out;
}

// hover(config, pitches [deg] or None, speed or None, climb): the sweep of `rotorbeam hover`
// (analysis/hover_sweep.hpp) without the files: per pitch the scalars of hover.csv/hover.json
// and, rows by pitch, the spanwise arrays of hover.json's "span" (angles in degrees, as there).
py::dict hover(const RunConfig& config, const std::optional<std::vector<double>>& pitch,
               const std::optional<double>& speed, double climb) {
  constexpr double kDegree = std::numbers::pi / 180.0;
  HoverSweepOptions options;
  options.pitches_deg =
      pitch ? *pitch : std::vector<double>{config.parameters.angle_of_attack / kDegree};
  options.angular_velocity = speed;
  options.climb_speed = climb;
  const HoverSweep sweep(config.parameters, config.discretization, std::move(options));
  std::vector<HoverSweepPoint> results;
  {
    py::gil_scoped_release release;
    results = sweep.run();
  }
  const auto n = static_cast<Eigen::Index>(results.size());
  const auto column = [&](double HoverSweepPoint::*member) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = results[static_cast<std::size_t>(i)].*member;
    return v;
  };
  std::vector<HoverPoint> points;
  for (const HoverSweepPoint& result : results) points.push_back(result.performance);
  const auto scalars = [&](double HoverPoint::*member) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = points[static_cast<std::size_t>(i)].*member;
    return v;
  };
  const Eigen::Index m = points.front().stations.size();
  const auto span = [&](Eigen::VectorXd HoverPoint::*member, double scale) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows(n, m);
    for (Eigen::Index i = 0; i < n; ++i)
      rows.row(i) = (points[static_cast<std::size_t>(i)].*member).transpose() * scale;
    return rows;
  };
  py::dict out;
  out["method"] = to_string(sweep.system(0).method());
  out["aerodynamics"] = sweep.system(0).aerodynamics().name();
  out["climb_speed"] = climb;
  out["pitch_deg"] = column(&HoverSweepPoint::pitch_deg);
  out["omega"] = column(&HoverSweepPoint::angular_velocity);
  out["hover_omega"] = column(&HoverSweepPoint::hover_angular_velocity);
  out["steady_climb_rate"] = column(&HoverSweepPoint::steady_climb_rate);
  out["thrust"] = scalars(&HoverPoint::thrust);
  out["torque"] = scalars(&HoverPoint::torque);
  out["power"] = scalars(&HoverPoint::power);
  out["CT"] = scalars(&HoverPoint::thrust_coefficient);
  out["CP"] = scalars(&HoverPoint::power_coefficient);
  out["figure_of_merit"] = scalars(&HoverPoint::figure_of_merit);
  out["tip_deflection"] = scalars(&HoverPoint::tip_deflection);
  out["uniform_inflow"] = scalars(&HoverPoint::uniform_inflow);
  out["x"] = points.front().stations;
  out["induced_velocity"] = span(&HoverPoint::induced_velocity, 1.0);
  out["inflow_angle_deg"] = span(&HoverPoint::inflow_angle, 1.0 / kDegree);
  out["angle_of_attack_deg"] = span(&HoverPoint::angle_of_attack, 1.0 / kDegree);
  out["lift_coefficient"] = span(&HoverPoint::lift_coefficient, 1.0);
  out["thrust_per_length"] = span(&HoverPoint::thrust_per_length, 1.0);
  out["deflection"] = span(&HoverPoint::deflection, 1.0);
  return out;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def("modes", &modes, py::arg("config"), py::arg("speeds"),
        "Natural frequencies; see rotorbeam.modes");
  m.def("campbell", &campbell, py::arg("config"), py::arg("speeds"), py::arg("modes"),
        py::arg("harmonics"), py::arg("catch_sigint"), "Campbell diagram; see rotorbeam.campbell");
  m.def("linearize", &linearization, py::arg("config"), py::arg("speed"),
        "Linearization; see rotorbeam.linearize");
  m.def("hover", &hover, py::arg("config"), py::arg("pitch"), py::arg("speed"), py::arg("climb"),
        "Hover/climb performance; see rotorbeam.hover");
}

}  // namespace rotorbeam::python
