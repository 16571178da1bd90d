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

// Every particle with an unknown.
std::vector<std::size_t> particles_with_unknowns(const DofMap& dofs) {
  std::vector<std::size_t> out;
  for (std::size_t p = 0; p < dofs.index.size() / 3; ++p) {
    if (dofs.dof(p, 0) >= 0 || dofs.dof(p, 1) >= 0 || dofs.dof(p, 2) >= 0) out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<std::size_t> moved_particles(const Eigen::MatrixXd& modes, const DofMap& dofs,
                                         double relative_share) {
  const std::size_t np = dofs.index.size() / 3;
  std::vector<double> share(np, 0.0);
  double top = 0.0;
  for (std::size_t p = 0; p < np; ++p) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t dof = dofs.dof(p, k);
      if (dof >= 0) share[p] += modes.row(static_cast<Eigen::Index>(dof)).squaredNorm();
    }
    top = std::max(top, share[p]);
  }
  std::vector<std::size_t> out;
  for (std::size_t p = 0; p < np; ++p) {
    if (top > 0.0 && share[p] > relative_share * top) out.push_back(p);
  }
  return out;
}

double floppy_shift(const SparseMatrix& lower, double tolerance) {
  return lower.rows() ? tolerance * lower.diagonal().cwiseAbs().maxCoeff() : 0.0;
}

ZeroModes find_zero_modes(const SparseMatrix& lower, const DofMap& dofs, double tolerance,
                          const ShiftedSolve& solve) {
  ZeroModes out;
  FloppyReport& rep = out.report;
  const Eigen::Index n = lower.rows();
  if (n == 0) return out;
  const double shift = floppy_shift(lower, tolerance);
  if (!(shift > 0.0)) {  // no stiffness at all: every unknown is free
    rep.modes = static_cast<std::size_t>(n);
    rep.particles = particles_with_unknowns(dofs);
    out.basis = Eigen::MatrixXd::Identity(n, n);
    return out;
  }
  // Subspace inverse iteration with K + s I: null directions grow by 1/s per step, the rest by
  // at most 1/lambda_min, and Rayleigh-Ritz separates the directions within the block. Ritz
  // values below s = tolerance * max diagonal are zero modes (below -s: unstable); soft but
  // finite modes above it are legitimate stiffness. The block doubles until it holds more than
  // the null space.
  const SparseMatrix full = lower.selfadjointView<Eigen::Lower>();
  Eigen::Index block = std::min<Eigen::Index>(n, 8);
  Eigen::MatrixXd basis;
  Eigen::VectorXd ritz;
  for (;;) {
    Eigen::MatrixXd q = orthonormalise(start_block(n, block));
    for (int it = 0; it < 5; ++it) q = orthonormalise(solve(q));
    const Eigen::MatrixXd h = q.transpose() * (full * q);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (h + h.transpose()));
    ritz = eig.eigenvalues();
    basis = q * eig.eigenvectors();
    Eigen::Index null = 0;
    for (Eigen::Index k = 0; k < block; ++k) null += ritz[k] < shift;
    if (null < block || block == n) break;
    block = std::min<Eigen::Index>(n, 2 * block);
  }
  // Ritz values ascend: the negative modes come first, then the zero modes.
  for (Eigen::Index k = 0; k < ritz.size(); ++k) {
    rep.negative_modes += ritz[k] < -shift;
    rep.modes += std::abs(ritz[k]) <= shift;
  }
  const auto neg = static_cast<Eigen::Index>(rep.negative_modes);
  const auto zero = static_cast<Eigen::Index>(rep.modes);
  rep.particles = moved_particles(basis.leftCols(neg + zero), dofs);
  out.basis = basis.middleCols(neg, zero);
  return out;
}

FloppyReport analyse_floppy_modes(const SparseMatrix& lower, const DofMap& dofs, double tolerance) {
  if (lower.rows() == 0) return {};
  const double scale = lower.diagonal().cwiseAbs().maxCoeff();
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> ldlt(lower);
  const Eigen::VectorXd d = ldlt.vectorD();
  Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> shifted;
  shifted.setShift(floppy_shift(lower, tolerance));
  shifted.compute(lower);
  FloppyReport rep =
      find_zero_modes(lower, dofs, tolerance, [&](const Eigen::MatrixXd& b) -> Eigen::MatrixXd {
        return shifted.solve(b);
      }).report;
  rep.pivot_ratio = d.size() && scale > 0.0 ? d.minCoeff() / scale : 0.0;
  // Sylvester's law of inertia: the negative pivots of LDL^T of K + s I count the eigenvalues
  // below -s, also those that the inverse iteration's block did not reach (a soft positive
  // spectrum nearer to -s). Those are located by the unknowns of their pivots.
  const Eigen::VectorXd ds = shifted.vectorD();
  std::size_t negative = 0;
  std::vector<std::size_t> located;
  for (Eigen::Index k = 0; k < ds.size(); ++k) {
    if (!(ds[k] < 0.0)) continue;
    ++negative;
    const Eigen::Index dof = shifted.permutationPinv().indices()[k];
    for (std::size_t p = 0; p < dofs.index.size() / 3; ++p) {
      for (int c = 0; c < 3; ++c) {
        if (dofs.dof(p, c) == dof) located.push_back(p);
      }
    }
  }
  if (negative > rep.negative_modes) {
    rep.negative_modes = negative;
    if (rep.particles.empty() || rep.modes > 0) {
      rep.particles.insert(rep.particles.end(), located.begin(), located.end());
      std::sort(rep.particles.begin(), rep.particles.end());
      rep.particles.erase(std::unique(rep.particles.begin(), rep.particles.end()),
                          rep.particles.end());
    }
  }
  return rep;
}

std::string mode_particle_list(const FloppyReport& report, const std::vector<std::int64_t>& ids) {
  std::string list;
  const std::size_t shown = std::min<std::size_t>(report.particles.size(), 20);
  for (std::size_t k = 0; k < shown; ++k) {
    list += (k ? ", " : "") + std::to_string(ids[report.particles[k]]);
  }
  if (report.particles.size() > shown) {
    list += fmt::format(" and {} more", report.particles.size() - shown);
  }
  return list;
}

std::string unstable_message(const FloppyReport& report, const std::vector<std::int64_t>& ids) {
  return fmt::format(
      "unstable prestressed state: {} negative mode{} involving particles {} (ids); the packing "
      "is not a stable equilibrium of its overlap springs",
      report.negative_modes, report.negative_modes == 1 ? "" : "s",
      mode_particle_list(report, ids));
}

std::string zero_mode_summary(const FloppyReport& report, const std::vector<std::int64_t>& ids) {
  return fmt::format("{} zero mode{} (mechanisms) involving particles {} (ids)", report.modes,
                     report.modes == 1 ? "" : "s", mode_particle_list(report, ids));
}

}  // namespace granmod::elasticity
