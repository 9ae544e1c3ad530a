#include "rotorbeam/io/analysis_files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace rotorbeam {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * std::numbers::pi);
constexpr double kHzPerRadS = 1.0 / (2.0 * std::numbers::pi);

nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

}  // namespace

std::string campbell_csv(const CampbellDiagram& diagram) {
  const Eigen::Index modes = diagram.frequencies.cols();
  std::string text = "speed_rad_s,speed_rpm";
  for (Eigen::Index k = 1; k <= modes; ++k) text += fmt::format(",omega_{}_rad_s", k);
  for (Eigen::Index k = 1; k <= modes; ++k) text += fmt::format(",f_{}_hz", k);
  text += '\n';
  for (Eigen::Index i = 0; i < diagram.speeds.size(); ++i) {
    text += fmt::format("{:.17g},{:.17g}", diagram.speeds[i], diagram.speeds[i] * kRpmPerRadS);
    for (Eigen::Index k = 0; k < modes; ++k)
      text += fmt::format(",{:.17g}", diagram.frequencies(i, k));
    for (Eigen::Index k = 0; k < modes; ++k)
      text += fmt::format(",{:.17g}", diagram.frequencies(i, k) * kHzPerRadS);
    text += '\n';
  }
  return text;
}

nlohmann::json to_json(const CampbellDiagram& diagram) {
  nlohmann::json crossings = nlohmann::json::array();
  for (const CampbellCrossing& c : diagram.crossings) {
    crossings.push_back({{"mode", c.mode},
                         {"harmonic", c.harmonic},
                         {"line", std::to_string(c.harmonic) + "P"},
                         {"speed_rad_s", c.speed},
                         {"speed_rpm", c.speed * kRpmPerRadS},
                         {"frequency_rad_s", c.frequency},
                         {"frequency_hz", c.frequency * kHzPerRadS}});
  }
  nlohmann::json divergences = nlohmann::json::array();
  for (const CampbellDivergence& d : diagram.divergences) {
    divergences.push_back(
        {{"mode", d.mode}, {"speed_rad_s", d.speed}, {"speed_rpm", d.speed * kRpmPerRadS}});
  }
  nlohmann::json labels = nlohmann::json::array();
  for (std::size_t k = 0; k < diagram.labels.size(); ++k) {
    const auto column = static_cast<Eigen::Index>(k);
    labels.push_back(
        {{"mode", k + 1},
         {"label", diagram.labels[k].text()},
         {"field", diagram.labels[k].field},
         {"index", diagram.labels[k].index},
         {"min_tracking_mac",
          diagram.tracking_mac.rows() > 0 ? diagram.tracking_mac.col(column).minCoeff() : 1.0}});
  }
  nlohmann::json participation = nlohmann::json::object();
  for (std::size_t f = 0; f < diagram.fields.size() && f < diagram.participation.size(); ++f)
    participation[diagram.fields[f]] = matrix_json(diagram.participation[f]);
  return {{"speeds_rad_s", vector_json(diagram.speeds)},
          {"modes", diagram.frequencies.cols()},
          {"mode_labels", labels},
          {"participation", participation},
          {"crossings", crossings},
          {"divergences", divergences},
          {"interrupted", diagram.interrupted}};
}

nlohmann::json to_json(const std::vector<LinearMode>& modes) {
  nlohmann::json list = nlohmann::json::array();
  for (const LinearMode& m : modes) {
    list.push_back({{"re", m.eigenvalue.real()},
                    {"im", m.eigenvalue.imag()},
                    {"frequency_hz", m.frequency_hz},
                    {"damped_frequency_hz", m.damped_frequency_hz},
                    {"damping_ratio", m.damping_ratio},
                    {"label", m.label}});
  }
  return list;
}

nlohmann::json to_json(const Linearization& lin) {
  nlohmann::json out = {{"speed_rad_s", lin.speed},
                        {"trim",
                         {{"torque", lin.trim.torque},
                          {"force", lin.trim.force},
                          {"beam_coordinates", vector_json(lin.trim.beam_coordinates)}}},
                        {"hub", "held by the trim force (hover, h-dot = 0)"},
                        {"state", vector_json(lin.state)},
                        {"input", vector_json(lin.input)},
                        {"A", matrix_json(lin.A)},
                        {"B", matrix_json(lin.B)},
                        {"open_loop", to_json(lin.open_loop)}};
  if (lin.gain.size() > 0) {
    out["gain"] = matrix_json(lin.gain);
    out["closed_loop"] = to_json(lin.closed_loop);
  }
  return out;
}

}  // namespace rotorbeam
