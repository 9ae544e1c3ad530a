#include "structured_newton_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace rotorbeam {

namespace {
// q index i (h, θ, c_k at 2 + k) ↔ its position and rate in the state (docs/model.md (D42)).
constexpr int position_of(int i) { return 2 * i; }
constexpr int rate_of(int i) { return 2 * i + 1; }

void resize(Eigen::VectorXd& v, Eigen::Index size) {
  if (v.size() != size) v.resize(size);
}
void resize(Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) m.resize(rows, cols);
}
}  // namespace

void StructuredNewtonSolver::set_jacobian(const ForceJacobian& parts) {
  n_ = static_cast<int>(parts.beam_mass.size());
  const int q = n_ + 2;
  parts_.height_mass = parts.height_mass;
  parts_.angle_inertia = parts.angle_inertia;
  parts_.blades = parts.blades;
  parts_.height_coupling = parts.height_coupling;
  parts_.angle_coupling = parts.angle_coupling;
  parts_.beam_mass = parts.beam_mass;
  parts_.inflow_forces = parts.inflow_forces;
  resize(position_, q, q);
  resize(velocity_, q, q);
  resize(position_rates_, q);
  resize(velocity_rates_, q);
  for (int j = 0; j < q; ++j) {
    position_.col(j) = parts.local.col(position_of(j));
    velocity_.col(j) = parts.local.col(rate_of(j));
    position_rates_[j] = parts.inflow_rates[position_of(j)];
    velocity_rates_[j] = parts.inflow_rates[rate_of(j)];
  }
  // The half-bandwidth of the beam blocks: the farthest exact nonzero from the diagonal.
  int bandwidth = 0;
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i < n_; ++i) {
      if (std::abs(i - j) > bandwidth &&
          (position_(2 + i, 2 + j) != 0.0 || velocity_(2 + i, 2 + j) != 0.0)) {
        bandwidth = std::abs(i - j);
      }
    }
  }
  bandwidth_ = bandwidth;
  band_.resize(static_cast<std::size_t>((3 * bandwidth_ + 1) * n_));
  pivots_.resize(static_cast<std::size_t>(n_));
  if (border_columns_.rows() != n_) border_columns_.resize(n_, 3);
  if (border_rows_.cols() != n_) border_rows_.resize(3, n_);
  for (auto* v : {&rates_, &positions_, &rhs_}) resize(*v, q);
  resize(beam_, n_);
}

double StructuredNewtonSolver::reduced(int i, int j) const {
  double mass = 0.0;  // M(q)_ij, the arrow (force_jacobian.hpp)
  if (i == j) {
    mass = i == 0 ? parts_.height_mass : i == 1 ? parts_.angle_inertia : parts_.beam_mass[i - 2];
  } else if (i < 2 && j >= 2) {
    mass = parts_.blades * (i == 0 ? parts_.height_coupling[j - 2] : parts_.angle_coupling[j - 2]);
  } else if (j < 2 && i >= 2) {
    mass = j == 0 ? parts_.height_coupling[i - 2] : parts_.angle_coupling[i - 2];
  }
  return mass - gamma_ * velocity_(i, j) - gamma_ * gamma_ * position_(i, j);
}

bool StructuredNewtonSolver::factor(double gamma) {
  gamma_ = gamma;
  const int kl = bandwidth_, ku = bandwidth_, ldab = 2 * kl + ku + 1;
  std::fill(band_.begin(), band_.end(), 0.0);
  for (int j = 0; j < n_; ++j) {
    for (int i = std::max(0, j - ku); i <= std::min(n_ - 1, j + kl); ++i) {
      band_[static_cast<std::size_t>(kl + ku + i - j + j * ldab)] = reduced(2 + i, 2 + j);
    }
  }
  if (n_ > 0 && LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, n_, n_, kl, ku, band_.data(), ldab,
                                    pivots_.data()) != 0) {
    return false;
  }
  // The border: h, θ and z = wᵀ x_p with G = G_local + u wᵀ, w = −(γ r_v + γ² r_q).
  const Eigen::VectorXd& u = parts_.inflow_forces;
  const auto w = [&](int j) {
    return -(gamma * velocity_rates_[j] + gamma * gamma * position_rates_[j]);
  };
  for (int k = 0; k < n_; ++k) {
    border_columns_(k, 0) = reduced(2 + k, 0);
    border_columns_(k, 1) = reduced(2 + k, 1);
    border_columns_(k, 2) = u[2 + k];
    border_rows_(0, k) = reduced(0, 2 + k);
    border_rows_(1, k) = reduced(1, 2 + k);
    border_rows_(2, k) = w(2 + k);
  }
  corner_ << reduced(0, 0), reduced(0, 1), u[0], reduced(1, 0), reduced(1, 1), u[1], w(0), w(1),
      -1.0;
  if (n_ > 0 && LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', n_, kl, ku, 3, band_.data(), ldab,
                                    pivots_.data(), border_columns_.data(), n_) != 0) {
    return false;
  }
  const Eigen::Matrix3d schur = corner_ - border_rows_ * border_columns_;
  schur_.compute(schur);
  const double determinant = schur_.determinant();
  return std::isfinite(determinant) && determinant != 0.0;
}

void StructuredNewtonSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& b,
                                   Eigen::Ref<Eigen::VectorXd> x) {
  const int q = n_ + 2, kl = bandwidth_, ku = bandwidth_, ldab = 2 * kl + ku + 1;
  for (int i = 0; i < q; ++i) {
    positions_[i] = b[position_of(i)];
    rates_[i] = b[rate_of(i)];
  }
  // rhs = M b_p + γ (Pq b_q + u (r_q · b_q)), Pq's beam block used within its band only.
  const double inflow = gamma_ * position_rates_.dot(positions_);
  const auto& d = parts_.beam_mass;
  const auto& h = parts_.height_coupling;
  const auto& a = parts_.angle_coupling;
  rhs_[0] = parts_.height_mass * rates_[0] + parts_.blades * h.dot(rates_.tail(n_));
  rhs_[1] = parts_.angle_inertia * rates_[1] + parts_.blades * a.dot(rates_.tail(n_));
  for (int i = 0; i < 2; ++i) rhs_[i] += gamma_ * position_.row(i).dot(positions_);
  for (int k = 0; k < n_; ++k) {
    double sum = position_(2 + k, 0) * positions_[0] + position_(2 + k, 1) * positions_[1];
    for (int j = std::max(0, k - kl); j <= std::min(n_ - 1, k + ku); ++j)
      sum += position_(2 + k, 2 + j) * positions_[2 + j];
    rhs_[2 + k] = h[k] * rates_[0] + a[k] * rates_[1] + d[k] * rates_[2 + k] + gamma_ * sum;
  }
  rhs_ += inflow * parts_.inflow_forces;
  // Bordered band solve: y = G_cc⁻¹ rhs_c, (H − F Y) s = rhs_b − F y, x_c = y − Y s.
  beam_ = rhs_.tail(n_);
  if (n_ > 0) {
    LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', n_, kl, ku, 1, band_.data(), ldab, pivots_.data(),
                        beam_.data(), n_);
  }
  const Eigen::Vector3d border_rhs = Eigen::Vector3d(rhs_[0], rhs_[1], 0.0) - border_rows_ * beam_;
  const Eigen::Vector3d border = schur_.solve(border_rhs);
  beam_.noalias() -= border_columns_ * border;
  rates_[0] = border[0];
  rates_[1] = border[1];
  rates_.tail(n_) = beam_;
  for (int i = 0; i < q; ++i) {
    x[position_of(i)] = positions_[i] + gamma_ * rates_[i];
    x[rate_of(i)] = rates_[i];
  }
}

}  // namespace rotorbeam
