#pragma once
// The beam's natural frequencies with the hub spinning at a constant speed Ω and held
// vertically, air off (docs/model.md (D62)): with θ̈ = 0 imposed, the beam equations reduce to
//
//     M_cc c̈ + K_Ω c = 0,    K_Ω = K + Ω² (K_G − sin²α M_cc),
//
// K the bending stiffness, K_G the centrifugal stiffening (zero when it is off), M_cc the
// diagonal beam mass. For assumed modes K_Ω is symmetric and the problem symmetric-definite;
// the collocated finite differences give a non-symmetric K_Ω whose eigenvalues are
// nevertheless real. One eigenproblem of the beam's size per speed.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

/// The beam's modes at one hub speed: ω_k² ascending and their shapes, the columns of Φ in the
/// beam coordinates c, each scaled to unit kinetic norm Φ_kᵀ M_cc Φ_k = 1 [kg], so that |a_k|²
/// of c = Φ a is mode k's share of the kinetic energy.
struct RotatingModes {
  Eigen::VectorXd squared_frequencies;  ///< ω_k² [rad²/s²]; negative for a divergent mode
  Eigen::MatrixXd shapes;               ///< n × n [coordinate units per √kg]
};

class RotatingFrequencies {
 public:
  /// Keeps a reference to `system`, which must outlive this object.
  explicit RotatingFrequencies(const HubBeamSystem& system);

  /// ω_k² [rad²/s²] at hub speed `speed` [rad/s], ascending; negative for a mode that the
  /// centrifugal softening has made statically divergent.
  const Eigen::VectorXd& squared_frequencies(double speed);
  /// ω_k² and the shapes at `speed` [rad/s]: the same eigenproblem with its eigenvectors.
  const RotatingModes& modes(double speed);
  /// ω_k [rad/s], ascending; NaN for a divergent mode (ω_k² < 0).
  Eigen::VectorXd frequencies(double speed);
  /// Largest |Im λ| / |λ| of the last non-symmetric solve (0 on the symmetric path): how far
  /// the computed eigenvalues are from the real ones they should be.
  double last_imaginary_part() const { return imaginary_part_; }
  bool symmetric() const { return symmetric_; }
  int size() const { return static_cast<int>(mass_.size()); }

 private:
  const HubBeamSystem& system_;
  bool symmetric_ = false;
  double sin2_alpha_ = 0.0;
  Eigen::VectorXd mass_;  ///< M_cc diagonal [kg]
  Eigen::VectorXd inverse_sqrt_mass_;
  Eigen::MatrixXd operator_;  ///< scaled K_Ω at the current speed
  Eigen::VectorXd squared_;
  RotatingModes modes_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> symmetric_solver_;
  Eigen::EigenSolver<Eigen::MatrixXd> general_solver_;
  double imaginary_part_ = 0.0;

  /// operator_ at `speed` (see squared_frequencies).
  void form_operator(double speed);
  /// Solves the eigenproblem of operator_ into squared_ (ascending), and into modes_ too when
  /// `with_shapes`.
  void solve(bool with_shapes);
};

}  // namespace rotorbeam
