#pragma once
// Floppy-mode detection (DESIGN.md section 2: "any floppy mode left is detected and reported,
// never silently regularised into a wrong answer"). A stiffness matrix whose factorisation
// fails or has a pivot below `tolerance` times the largest is analysed by subspace inverse
// iteration with the slightly shifted matrix K + s I (s = tolerance * max diagonal), which
// separates the null space from the rest of the spectrum by many orders of magnitude; the Ritz
// values below s are the zero modes (below -s: negative modes of an unstable prestressed
// state). Particles with a non-negligible share of the null-space projector are
// reported. (Pivot counts of a singular LDL^T are not reliable: a zero pivot breaks it down.)
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/stiffness.hpp"

namespace granmod::elasticity {

struct FloppyReport {
  std::size_t modes = 0;               // zero modes (global translations are already fixed)
  std::size_t negative_modes = 0;      // negative eigenvalues (an unstable prestressed state)
  std::vector<std::size_t> particles;  // indices of the particles the modes move
  double pivot_ratio = 0.0;            // smallest pivot of LDL^T / largest diagonal
};

/// Thrown instead of returning moduli of a singular network.
class FloppyNetworkError : public ComputeError {
 public:
  FloppyNetworkError(const std::string& message, FloppyReport report)
      : ComputeError(message), report_(std::move(report)) {}
  const FloppyReport& report() const { return report_; }

 private:
  FloppyReport report_;
};

/// Analyses the lower-triangle stiffness matrix for zero (and negative) modes.
FloppyReport analyse_floppy_modes(const SparseMatrix& lower, const DofMap& dofs, double tolerance);

/// "floppy network: M zero modes involving particles 3, 4, ... (ids)", ids from `ids`.
std::string floppy_message(const FloppyReport& report, const std::vector<std::int64_t>& ids);

}  // namespace granmod::elasticity
