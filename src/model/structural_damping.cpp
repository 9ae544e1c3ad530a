#include "model/structural_damping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rotorbeam {

double stiffness_damping_factor(double damping_ratio, double lowest_eigenvalue) {
  if (!(lowest_eigenvalue > 0.0))
    throw std::logic_error("structural damping: K is not positive definite");
  return 2.0 * damping_ratio / std::sqrt(lowest_eigenvalue);
}

// An overdamped mode's fast root −(μω² + √(μ²ω⁴ − 4ω²))/2 lies on the negative real axis, where
// RK4 is stable only to 2.785; the left half-plane's smallest radius of its region is 2.6155 (at
// 123°). Scaling the largest |λ| by 2√2/2.6155 lets the imaginary-axis bound (D44) keep every
// damped eigenvalue inside the region.
double damped_step_frequency(const Eigen::VectorXcd& squared_frequencies, double damping_factor) {
  constexpr double kRegionScale = 2.0 * std::numbers::sqrt2 / 2.6155;
  double largest = 0.0;
  for (Eigen::Index k = 0; k < squared_frequencies.size(); ++k) {
    const double omega2 = std::max(0.0, std::abs(squared_frequencies[k]));
    const double linear = damping_factor * omega2;  // μω² [1/s]
    const double discriminant = linear * linear - 4.0 * omega2;
    const double modulus =
        discriminant >= 0.0 ? 0.5 * (linear + std::sqrt(discriminant)) : std::sqrt(omega2);
    largest = std::max(largest, modulus);
  }
  return kRegionScale * largest;
}

}  // namespace rotorbeam
