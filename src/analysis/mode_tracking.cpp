#include "rotorbeam/analysis/mode_tracking.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace rotorbeam {

Eigen::MatrixXd modal_assurance(const Eigen::MatrixXd& previous, const Eigen::MatrixXd& current,
                                const Eigen::VectorXd& mass) {
  const Eigen::MatrixXd cross = previous.transpose() * mass.asDiagonal() * current;
  const Eigen::VectorXd previous_norm =
      (previous.array().square().colwise() * mass.array()).colwise().sum().transpose();
  const Eigen::VectorXd current_norm =
      (current.array().square().colwise() * mass.array()).colwise().sum().transpose();
  return (cross.array().square() / (previous_norm * current_norm.transpose())
                                       .array()
                                       .max(std::numeric_limits<double>::min()))
      .matrix();
}

std::vector<int> match_modes(const Eigen::MatrixXd& mac) {
  const Eigen::Index rows = mac.rows(), cols = mac.cols();
  if (rows > cols) throw std::invalid_argument("match_modes: more rows than columns");
  std::vector<std::tuple<double, Eigen::Index, Eigen::Index>> pairs;
  pairs.reserve(static_cast<std::size_t>(rows * cols));
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) pairs.emplace_back(mac(i, j), i, j);
  // Descending MAC; ties by row, then column, so the result does not depend on the sort.
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::make_pair(std::get<1>(a), std::get<2>(a)) <
           std::make_pair(std::get<1>(b), std::get<2>(b));
  });
  std::vector<int> match(static_cast<std::size_t>(rows), -1);
  std::vector<bool> taken(static_cast<std::size_t>(cols), false);
  Eigen::Index matched = 0;
  for (const auto& [value, i, j] : pairs) {
    if (matched == rows) break;
    if (match[static_cast<std::size_t>(i)] >= 0 || taken[static_cast<std::size_t>(j)]) continue;
    match[static_cast<std::size_t>(i)] = static_cast<int>(j);
    taken[static_cast<std::size_t>(j)] = true;
    ++matched;
  }
  return match;
}

std::vector<BeamField> beam_fields(const HubBeamSystem& system) {
  return {BeamField{"flatwise", 0, system.num_beam_coordinates()}};
}

Eigen::VectorXd field_participation(const Eigen::VectorXd& shape, const Eigen::VectorXd& mass,
                                    const std::vector<BeamField>& fields) {
  Eigen::VectorXd share(static_cast<Eigen::Index>(fields.size()));
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const auto segment = shape.segment(fields[f].first, fields[f].count);
    share[static_cast<Eigen::Index>(f)] =
        segment.cwiseAbs2().dot(mass.segment(fields[f].first, fields[f].count));
  }
  const double total = share.sum();
  return total > 0.0 ? Eigen::VectorXd(share / total) : share;
}

std::vector<ModeLabel> label_modes(const Eigen::MatrixXd& shapes, const Eigen::VectorXd& mass,
                                   const std::vector<BeamField>& fields) {
  std::vector<ModeLabel> labels;
  std::map<std::string, int> count;
  for (Eigen::Index k = 0; k < shapes.cols(); ++k) {
    Eigen::Index dominant = 0;
    field_participation(shapes.col(k), mass, fields).maxCoeff(&dominant);
    const std::string& field = fields[static_cast<std::size_t>(dominant)].name;
    labels.push_back({field, ++count[field]});
  }
  return labels;
}

}  // namespace rotorbeam
