#pragma once
// The Riccati differential equation by Hamiltonian steps (Davison–Maki with re-initialisation,
// docs/model.md (D79)): needs no stabilizing CARE solution. Private to src/care/.

#include <string>
#include <vector>

#include "dense_kernels.hpp"

namespace rotorbeam::care {

/// X at each backward time τ_k = t_f − t_k [s] (any order) of −Ẋ = AᵀX + XA − XGX + Q,
/// X(t_f) = Q_f: the flow of H = [−A G; Q Aᵀ] over steps h with ρ h ≤ max_growth,
/// ρ = max Re λ(H), each step X ← (Φ₂₁ + Φ₂₂ X)(Φ₁₁ + Φ₁₂ X)⁻¹, Φ = e^{H h}. `steps` counts
/// them. False, with `why`, when X escapes to infinity (Φ₁₁ + Φ₁₂ X singular, or X not finite).
bool hamiltonian_steps_solution(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                                const MatrixXd& Qf, const std::vector<double>& backward_times,
                                double max_growth, std::vector<MatrixXd>& X, int& steps,
                                std::string& why);

}  // namespace rotorbeam::care
