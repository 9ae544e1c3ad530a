#pragma once
// Stiffness-proportional structural damping C = μ K (docs/model.md (D87), (D87a)): μ from the
// damping ratio at the first mode, and the explicit step's frequency of the damped system.

#include <Eigen/Core>

namespace rotorbeam {

/// μ = 2ζ/ω₁₀ [s] for the damping ratio ζ [-] and ω₁₀² [rad²/s²], the lowest eigenvalue of
/// M_cc⁻¹ K (std::logic_error unless positive).
double stiffness_damping_factor(double damping_ratio, double lowest_eigenvalue);

/// (D87a): with the undamped squared frequencies ω_k² (the eigenvalues of M⁻¹K, real parts used)
/// and μ, the largest |λ| of λ² + μω_k²λ + ω_k² = 0 times 2√2/2.6155 (RK4's imaginary-axis limit
/// over its region's smallest radius in the left half-plane) [rad/s].
double damped_step_frequency(const Eigen::VectorXcd& squared_frequencies, double damping_factor);

}  // namespace rotorbeam
