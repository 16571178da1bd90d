#include "granmod/elasticity/floppy.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "granmod/core/random.hpp"

namespace granmod::elasticity {

namespace {

// `cols` deterministic random vectors, the columns first..first+cols-1 of one fixed sequence.
Eigen::MatrixXd start_block(Eigen::Index n, Eigen::Index first, Eigen::Index cols) {
  const core::RandomStream rng(12345, core::StreamPurpose::test);
  Eigen::MatrixXd q(n, cols);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      q(i, j) =
          rng.uniform(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(first + j)) - 0.5;
    }
  }
  return q;
}

// a with its components along the orthonormal columns of `locked` removed (twice, for safety).
Eigen::MatrixXd deflated(Eigen::MatrixXd a, const Eigen::MatrixXd& locked) {
  for (int pass = 0; pass < 2 && locked.cols() > 0; ++pass) a -= locked * (locked.transpose() * a);
  return a;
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
  // finite modes above it are legitimate stiffness. A block stops when its null Ritz vectors
  // are converged (|K z - theta z| at the round-off of K). A block that is all null is locked,
  // and a fresh block, kept orthogonal to the locked vectors, looks for more, until a block
  // holds a direction that is not null.
  const SparseMatrix full = lower.selfadjointView<Eigen::Lower>();
  const double converged = 1e-12 * shift / tolerance * std::sqrt(static_cast<double>(n));
  Eigen::MatrixXd locked(n, 0);
  std::vector<double> locked_ritz;
  Eigen::MatrixXd basis;
  Eigen::VectorXd ritz;
  for (;;) {
    const Eigen::Index block = std::min<Eigen::Index>(n - locked.cols(), 8);
    if (block == 0) break;
    Eigen::MatrixXd q = orthonormalise(deflated(start_block(n, locked.cols(), block), locked));
    Eigen::Index null = 0;
    for (int it = 0; it < 8; ++it) {
      q = orthonormalise(deflated(solve(q), locked));
      const Eigen::MatrixXd kq = full * q;
      const Eigen::MatrixXd h = q.transpose() * kq;
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (h + h.transpose()));
      ritz = eig.eigenvalues();
      basis = q * eig.eigenvectors();
      const Eigen::MatrixXd kb = kq * eig.eigenvectors();
      null = 0;
      double worst = 0.0;
      for (Eigen::Index k = 0; k < block && ritz[k] < shift; ++k, ++null) {
        worst = std::max(worst, (kb.col(k) - ritz[k] * basis.col(k)).norm());
      }
      if (it > 0 && worst <= converged) break;
    }
    if (null < block) break;
    Eigen::MatrixXd grown(n, locked.cols() + block);
    grown << locked, basis;
    locked = std::move(grown);
    locked_ritz.insert(locked_ritz.end(), ritz.data(), ritz.data() + block);
    basis.resize(n, 0);
    ritz.resize(0);
  }
  // Every null direction, ordered by Ritz value: the negative modes first, then the zero modes.
  std::vector<std::pair<double, Eigen::Index>> order;
  const Eigen::Index found = locked.cols();
  for (Eigen::Index k = 0; k < found; ++k)
    order.emplace_back(locked_ritz[static_cast<std::size_t>(k)], k);
  for (Eigen::Index k = 0; k < ritz.size(); ++k) {
    if (ritz[k] < shift) order.emplace_back(ritz[k], found + k);
  }
  std::sort(order.begin(), order.end());
  Eigen::MatrixXd null_basis(n, static_cast<Eigen::Index>(order.size()));
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Eigen::Index col = order[k].second;
    null_basis.col(static_cast<Eigen::Index>(k)) =
        col < found ? locked.col(col) : basis.col(col - found);
    rep.negative_modes += order[k].first < -shift;
    rep.modes += std::abs(order[k].first) <= shift;
  }
  const auto neg = static_cast<Eigen::Index>(rep.negative_modes);
  const auto zero = static_cast<Eigen::Index>(rep.modes);
  rep.particles = moved_particles(null_basis.leftCols(neg + zero), dofs);
  out.basis = null_basis.middleCols(neg, zero);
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
  std::vector<std::size_t> owner(static_cast<std::size_t>(ds.size()));  // particle of each dof
  for (std::size_t i = 0; i < dofs.index.size(); ++i) {
    if (dofs.index[i] >= 0) owner[static_cast<std::size_t>(dofs.index[i])] = i / 3;
  }
  std::size_t negative = 0;
  std::vector<std::size_t> located;
  for (Eigen::Index k = 0; k < ds.size(); ++k) {
    if (!(ds[k] < 0.0)) continue;
    ++negative;
    located.push_back(owner[static_cast<std::size_t>(shifted.permutationPinv().indices()[k])]);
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
