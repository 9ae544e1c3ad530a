#include "rotorbeam/analysis/rotating_frequencies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace rotorbeam {

namespace {
bool is_symmetric(const Eigen::MatrixXd& M) {
  return (M - M.transpose()).lpNorm<Eigen::Infinity>() <= 1e-14 * M.lpNorm<Eigen::Infinity>();
}
}  // namespace

RotatingFrequencies::RotatingFrequencies(const HubBeamSystem& system)
    : system_(system),
      symmetric_(is_symmetric(system.stiffness_matrix()) &&
                 is_symmetric(system.centrifugal_stiffness_matrix())),
      mass_(system.beam_mass_diagonal()),
      inverse_sqrt_mass_(system.beam_mass_diagonal().cwiseSqrt().cwiseInverse()),
      operator_(mass_.size(), mass_.size()),
      squared_(mass_.size()),
      symmetric_solver_(mass_.size()),
      general_solver_(mass_.size()) {
  const double sin_alpha = std::sin(system.parameters().angle_of_attack);
  sin2_alpha_ = sin_alpha * sin_alpha;
}

void RotatingFrequencies::form_operator(double speed) {
  const Eigen::MatrixXd& K = system_.stiffness_matrix();
  const Eigen::MatrixXd& KG = system_.centrifugal_stiffness_matrix();
  const double speed2 = speed * speed;
  // M⁻¹ K_Ω = M⁻¹ (K + Ω² K_G) − Ω² sin²α I; on the symmetric path M^{-½} K_Ω M^{-½} instead,
  // which has the same eigenvalues.
  if (symmetric_) {
    operator_.noalias() =
        inverse_sqrt_mass_.asDiagonal() * (K + speed2 * KG) * inverse_sqrt_mass_.asDiagonal();
  } else {
    operator_.noalias() = mass_.cwiseInverse().asDiagonal() * (K + speed2 * KG);
  }
  operator_.diagonal().array() -= speed2 * sin2_alpha_;
}

void RotatingFrequencies::solve(bool with_shapes) {
  imaginary_part_ = 0.0;
  const Eigen::Index n = operator_.rows();
  if (symmetric_) {
    symmetric_solver_.compute(operator_,
                              with_shapes ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
    squared_ = symmetric_solver_.eigenvalues();  // ascending
    if (with_shapes) {
      // y of M^{-½} K_Ω M^{-½} y = ω² y with yᵀy = 1 is c = M^{-½} y with cᵀ M c = 1.
      modes_.squared_frequencies = squared_;
      modes_.shapes.noalias() = inverse_sqrt_mass_.asDiagonal() * symmetric_solver_.eigenvectors();
    }
    return;
  }
  general_solver_.compute(operator_, with_shapes);
  const auto& lambda = general_solver_.eigenvalues();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    order[static_cast<std::size_t>(i)] = i;
    if (lambda[i] != 0.0)
      imaginary_part_ = std::max(imaginary_part_, std::abs(lambda[i].imag()) / std::abs(lambda[i]));
  }
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return lambda[a].real() < lambda[b].real(); });
  for (Eigen::Index k = 0; k < n; ++k)
    squared_[k] = lambda[order[static_cast<std::size_t>(k)]].real();
  if (!with_shapes) return;
  modes_.squared_frequencies = squared_;
  modes_.shapes.resize(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    // The eigenvalues are real (the note in the header), so are the vectors up to a phase:
    // rotate by the phase of the largest entry before taking the real part.
    Eigen::VectorXcd v = general_solver_.eigenvectors().col(order[static_cast<std::size_t>(k)]);
    Eigen::Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    v *= std::abs(v[largest]) / v[largest];
    Eigen::VectorXd shape = v.real();
    shape /= std::sqrt(shape.dot(mass_.asDiagonal() * shape));
    modes_.shapes.col(k) = shape;
  }
}

const Eigen::VectorXd& RotatingFrequencies::squared_frequencies(double speed) {
  form_operator(speed);
  solve(false);
  return squared_;
}

const RotatingModes& RotatingFrequencies::modes(double speed) {
  form_operator(speed);
  solve(true);
  return modes_;
}

Eigen::VectorXd RotatingFrequencies::frequencies(double speed) {
  const Eigen::VectorXd& squared = squared_frequencies(speed);
  return squared.unaryExpr([](double w2) {
    return w2 >= 0.0 ? std::sqrt(w2) : std::numeric_limits<double>::quiet_NaN();
  });
}

}  // namespace rotorbeam
