#pragma once
// Zero modes of a stiffness matrix (DESIGN.md section 2: mechanisms such as gear modes, chains
// of two-contact disks or loose clusters; negative modes of an unstable prestressed state). A
// stiffness matrix whose factorisation fails or has a pivot below `tolerance` times the largest
// is analysed by subspace inverse iteration with the slightly shifted matrix K + s I
// (s = tolerance * max diagonal), which separates the null space from the rest of the spectrum
// by many orders of magnitude; the Ritz values below s are the zero modes (below -s: negative
// modes). Particles with a non-negligible share of the null-space projector are reported.
// (Pivot counts of a singular LDL^T are not reliable: a zero pivot breaks it down.)
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/stiffness.hpp"

namespace granmod::elasticity {

struct FloppyReport {
  std::size_t modes = 0;               // zero modes (global translations are already fixed)
  std::size_t negative_modes = 0;      // negative eigenvalues (an unstable prestressed state)
  std::vector<std::size_t> particles;  // indices of the particles the modes move
  double pivot_ratio = 0.0;            // smallest pivot of LDL^T / largest diagonal
};

/// Thrown when no moduli exist: an unstable prestressed state (negative modes), or a load that
/// excites a zero mode of the prestressed stiffness (no static response).
class FloppyNetworkError : public ComputeError {
 public:
  FloppyNetworkError(const std::string& message, FloppyReport report)
      : ComputeError(message), report_(std::move(report)) {}
  const FloppyReport& report() const { return report_; }

 private:
  FloppyReport report_;
};

/// The zero modes and an orthonormal basis of them in the unknowns of `dofs` (one column per
/// zero mode; negative modes are counted in `report` and have no column).
struct ZeroModes {
  FloppyReport report;
  Eigen::MatrixXd basis;
};

/// Solves (K + floppy_shift I) X = B for a block of right-hand sides B.
using ShiftedSolve = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;

/// The particles whose share of the projector on the columns of `modes` (unknowns of `dofs`,
/// orthonormal columns) exceeds `relative_share` times the largest share.
std::vector<std::size_t> moved_particles(const Eigen::MatrixXd& modes, const DofMap& dofs,
                                         double relative_share = 1e-10);

/// The shift s = tolerance * max |K_ii| of the inverse iteration (0 for a zero matrix).
double floppy_shift(const SparseMatrix& lower, double tolerance);

/// Zero and negative modes of the lower-triangle stiffness matrix `lower`, by subspace inverse
/// iteration with `solve` (a factorisation of K + s I made by the caller, e.g. with the
/// symbolic analysis of K).
ZeroModes find_zero_modes(const SparseMatrix& lower, const DofMap& dofs, double tolerance,
                          const ShiftedSolve& solve);

/// The same with a simplicial LDL^T of K + s I, which also factorises an indefinite matrix
/// (an unstable prestressed state); `pivot_ratio` is that of the unshifted LDL^T.
FloppyReport analyse_floppy_modes(const SparseMatrix& lower, const DofMap& dofs, double tolerance);

/// "3, 4, 7 and 12 more": the ids (from `ids`) of the particles of `report`, at most 20 shown.
std::string mode_particle_list(const FloppyReport& report, const std::vector<std::int64_t>& ids);

/// "unstable prestressed state: M negative modes involving particles 3, 4, ... (ids); ...".
std::string unstable_message(const FloppyReport& report, const std::vector<std::int64_t>& ids);

/// "M zero modes (mechanisms) involving particles 3, 4, ... (ids)".
std::string zero_mode_summary(const FloppyReport& report, const std::vector<std::int64_t>& ids);

}  // namespace granmod::elasticity
