#include "granmod/elasticity/floppy.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "granmod/core/random.hpp"

namespace granmod::elasticity {

namespace {

// Orthonormal basis of `cols` deterministic random vectors.
Eigen::MatrixXd start_block(Eigen::Index n, Eigen::Index cols) {
  const core::RandomStream rng(12345, core::StreamPurpose::test);
  Eigen::MatrixXd q(n, cols);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      q(i, j) = rng.uniform(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j)) - 0.5;
    }
  }
  return q;
}

Eigen::MatrixXd orthonormalise(const Eigen::MatrixXd& a) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), a.cols());
}

}  // namespace

FloppyReport analyse_floppy_modes(const SparseMatrix& lower, const DofMap& dofs, double tolerance) {
  FloppyReport rep;
  const Eigen::Index n = lower.rows();
  if (n == 0) return rep;
  const double scale = lower.diagonal().cwiseAbs().maxCoeff();
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt(lower);
  const Eigen::VectorXd d = ldlt.vectorD();
  rep.pivot_ratio = d.size() && scale > 0.0 ? d.minCoeff() / scale : 0.0;
  if (!(scale > 0.0)) {
    rep.modes = static_cast<std::size_t>(n);
    for (std::size_t p = 0; p < dofs.index.size() / 3; ++p) {
      if (dofs.dof(p, 0) >= 0 || dofs.dof(p, 1) >= 0 || dofs.dof(p, 2) >= 0) {
        rep.particles.push_back(p);
      }
    }
    return rep;
  }

  // Subspace inverse iteration with K + s I: null directions grow by 1/s per step, the rest by
  // at most 1/lambda_min, and Rayleigh-Ritz separates the directions within the block. Ritz
  // values below s = tolerance * max diagonal are zero modes (below -s: unstable); soft but
  // finite modes above it are legitimate stiffness. The block doubles until it holds more than
  // the null space.
  const double shift = tolerance * scale;
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> shifted;
  shifted.setShift(shift);
  shifted.compute(lower);
  const SparseMatrix full = lower.selfadjointView<Eigen::Lower>();
  Eigen::Index block = std::min<Eigen::Index>(n, 8);
  Eigen::MatrixXd basis;
  Eigen::VectorXd ritz;
  for (;;) {
    Eigen::MatrixXd q = orthonormalise(start_block(n, block));
    for (int it = 0; it < 5; ++it) q = orthonormalise(shifted.solve(q));
    const Eigen::MatrixXd h = q.transpose() * (full * q);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (h + h.transpose()));
    ritz = eig.eigenvalues();
    basis = q * eig.eigenvectors();
    Eigen::Index null = 0;
    for (Eigen::Index k = 0; k < block; ++k) null += ritz[k] < shift;
    if (null < block || block == n) break;
    block = std::min<Eigen::Index>(n, 2 * block);
  }
  std::vector<Eigen::Index> null_cols;
  for (Eigen::Index k = 0; k < ritz.size(); ++k) {
    if (ritz[k] < -shift) {
      ++rep.negative_modes;
      null_cols.push_back(k);
    } else if (ritz[k] < shift) {
      ++rep.modes;
      null_cols.push_back(k);
    }
  }
  // Per-particle share of the null-space projector.
  const std::size_t np = dofs.index.size() / 3;
  std::vector<double> share(np, 0.0);
  double top = 0.0;
  for (std::size_t p = 0; p < np; ++p) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t dof = dofs.dof(p, k);
      if (dof < 0) continue;
      for (Eigen::Index col : null_cols) {
        share[p] +=
            basis(static_cast<Eigen::Index>(dof), col) * basis(static_cast<Eigen::Index>(dof), col);
      }
    }
    top = std::max(top, share[p]);
  }
  for (std::size_t p = 0; p < np; ++p) {
    if (top > 0.0 && share[p] > 1e-10 * top) rep.particles.push_back(p);
  }
  return rep;
}

std::string floppy_message(const FloppyReport& report, const std::vector<std::int64_t>& ids) {
  std::string list;
  const std::size_t shown = std::min<std::size_t>(report.particles.size(), 20);
  for (std::size_t k = 0; k < shown; ++k) {
    list += (k ? ", " : "") + std::to_string(ids[report.particles[k]]);
  }
  if (report.particles.size() > shown) {
    list += fmt::format(" and {} more", report.particles.size() - shown);
  }
  if (report.modes == 0) {
    return fmt::format(
        "unstable prestressed state: {} negative mode{} involving particles {} (ids); the "
        "packing is not a stable equilibrium of its overlap springs",
        report.negative_modes, report.negative_modes == 1 ? "" : "s", list);
  }
  std::string msg = fmt::format("floppy network: {} zero mode{} involving particles {} (ids)",
                                report.modes, report.modes == 1 ? "" : "s", list);
  if (report.negative_modes > 0) {
    msg += fmt::format("; and {} negative mode{} (unstable prestressed state)",
                       report.negative_modes, report.negative_modes == 1 ? "" : "s");
  }
  return msg;
}

}  // namespace granmod::elasticity
