#pragma once
// Identifying the beam's modes across hub speeds (docs/model.md (D110)): a mode is followed from
// one speed to the next by its shape, not by its place in the ascending order, so that two
// modes that cross or veer keep their names; and each mode is named by the field (bending
// plane) that carries its kinetic energy.
//
//   MAC_ij = (φ_iᵀ M ψ_j)² / ((φ_iᵀ M φ_i)(ψ_jᵀ M ψ_j))     (M the beam's mass diagonal)
//
// is 1 for the same shape and 0 for M-orthogonal ones (Allemang & Brown 1982, with the mass
// weighting that makes the modes of one speed mutually orthogonal).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rotorbeam/model/hub_beam_system.hpp"

namespace rotorbeam {

/// The mass-weighted modal assurance criterion between the columns of `previous` (rows of the
/// result) and of `current` (its columns); `mass` the diagonal M [kg].
Eigen::MatrixXd modal_assurance(const Eigen::MatrixXd& previous, const Eigen::MatrixXd& current,
                                const Eigen::VectorXd& mass);

/// match[i] = the column of `mac` paired with its row i, every row with a different column
/// (rows ≤ columns): the pairs are taken in descending MAC, each row and column once. Optimal
/// whenever the MAC matrix is close to a permutation, which a fine enough speed grid makes it.
std::vector<int> match_modes(const Eigen::MatrixXd& mac);

/// A bending field of the beam's coordinates: its name and which coordinates are its own.
struct BeamField {
  std::string name;  ///< "flatwise" (the paper's one field along the section normal)
  int first = 0;     ///< first coordinate index
  int count = 0;     ///< number of coordinates
};

/// The fields of `system`'s coordinates; today's beams have the one flatwise field.
std::vector<BeamField> beam_fields(const HubBeamSystem& system);

/// The kinetic-energy share of each field in the shape `shape` (sums to 1): fields × 1 [-].
Eigen::VectorXd field_participation(const Eigen::VectorXd& shape, const Eigen::VectorXd& mass,
                                    const std::vector<BeamField>& fields);

/// A mode's name: its dominant field and its rank among that field's modes at the first speed.
struct ModeLabel {
  std::string field;  ///< a BeamField name
  int index = 0;      ///< 1 = that field's lowest mode
  std::string text() const { return field + " " + std::to_string(index); }
};

/// Labels of the modes (columns of `shapes`, ascending in frequency): each by its dominant
/// field, numbered within that field in the order given.
std::vector<ModeLabel> label_modes(const Eigen::MatrixXd& shapes, const Eigen::VectorXd& mass,
                                   const std::vector<BeamField>& fields);

}  // namespace rotorbeam
