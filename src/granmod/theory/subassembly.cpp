#include "granmod/theory/subassembly.hpp"

#include <algorithm>

#include "granmod/elasticity/stiffness.hpp"

namespace granmod::theory {

int LocalSolution::member_index(std::uint32_t i) const {
  const auto it = std::find(members.begin(), members.end(), i);
  return it == members.end() ? -1 : static_cast<int>(it - members.begin());
}

namespace {

constexpr double kSingularTolerance = 1e-10;

/// Solves K x = b; pseudo-inverse when K is singular. Returns true if it was singular.
bool solve_dense(const Eigen::MatrixXd& k, const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  const Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() == Eigen::Success) {
    const Eigen::VectorXd diag = llt.matrixLLT().diagonal();
    const double ratio = diag.minCoeff() / diag.maxCoeff();
    if (ratio * ratio > kSingularTolerance) {
      x = llt.solve(b);
      return false;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double cut = kSingularTolerance * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(lambda.size());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) {
    if (lambda[i] > cut) inv[i] = 1.0 / lambda[i];
  }
  x = eig.eigenvectors() * inv.asDiagonal() * (eig.eigenvectors().transpose() * b);
  return true;
}

}  // namespace

std::vector<std::uint32_t> shell_members(const LocalContext& ctx,
                                         std::span<const std::uint32_t> seeds, int shells,
                                         LocalScratch& scratch) {
  std::vector<std::int32_t>& mark = scratch.slots();
  std::vector<std::uint32_t> members(seeds.begin(), seeds.end());
  for (std::uint32_t s : members) mark[s] = 0;
  std::size_t frontier_begin = 0;
  for (int shell = 0; shell < shells; ++shell) {
    const std::size_t frontier_end = members.size();
    if (frontier_begin == frontier_end) break;  // the network is covered: stop growing
    for (std::size_t k = frontier_begin; k < frontier_end; ++k) {
      for (std::uint32_t c : ctx.adjacency.contacts_of(members[k])) {
        const std::uint32_t other = packing::other_end(ctx.net, c, members[k]);
        if (mark[other] >= 0) continue;
        mark[other] = 0;
        members.push_back(other);
      }
    }
    frontier_begin = frontier_end;
  }
  for (std::uint32_t m : members) mark[m] = -1;
  return members;
}

LocalSolution solve_subassembly(const LocalContext& ctx, std::vector<std::uint32_t> members,
                                LocalScratch& scratch) {
  std::vector<std::int32_t>& slot = scratch.slots();
  for (std::size_t k = 0; k < members.size(); ++k) slot[members[k]] = static_cast<std::int32_t>(k);
  const int nd = ctx.rotations ? 3 : 2;  // unknowns per member
  const auto size = static_cast<Eigen::Index>(nd) * static_cast<Eigen::Index>(members.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(size, size);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(size, 3);
  const std::array<core::Mat2, 3> strains = elasticity::unit_strains();  // xx, yy, xy
  bool has_boundary = false;
  for (std::size_t mi = 0; mi < members.size(); ++mi) {
    const std::uint32_t a = members[mi];
    for (std::uint32_t c : ctx.adjacency.contacts_of(a)) {
      const std::uint32_t other = packing::other_end(ctx.net, c, a);
      const bool other_member = slot[other] >= 0;
      if (other_member && a != ctx.net.p[c]) continue;  // shared contacts: once, from p
      has_boundary = has_boundary || !other_member;
      const elasticity::ContactGeometry g{ctx.net.normal(c), ctx.net.branch(c),
                                          ctx.particles.radius[ctx.net.p[c]],
                                          ctx.particles.radius[ctx.net.q[c]], ctx.net.length[c]};
      const elasticity::Block6 blk = ctx.law.block(g);
      // Local row of each of the contact's 6 generalised displacements (-1: not an unknown).
      std::array<Eigen::Index, 6> row{};
      const std::int32_t sp = slot[ctx.net.p[c]], sq = slot[ctx.net.q[c]];
      for (int d = 0; d < 3; ++d) {
        const bool keep = ctx.rotations || d < 2;
        row[static_cast<std::size_t>(d)] = (sp >= 0 && keep) ? sp * nd + d : -1;
        row[static_cast<std::size_t>(d) + 3] = (sq >= 0 && keep) ? sq * nd + d : -1;
      }
      for (std::size_t i = 0; i < 6; ++i) {
        if (row[i] < 0) continue;
        for (std::size_t j = 0; j < 6; ++j) {
          if (row[j] >= 0) k(row[i], row[j]) += blk[i][j];
        }
      }
      for (int e = 0; e < 3; ++e) {
        const elasticity::Row6 load = ctx.law.strain_load(g, strains[static_cast<std::size_t>(e)]);
        for (std::size_t i = 0; i < 6; ++i) {
          if (row[i] >= 0) b(row[i], e) += load[i];
        }
      }
    }
  }
  if (!has_boundary) {  // the whole network: pin the first member's translations
    for (Eigen::Index d = 0; d < 2; ++d) {
      k.row(d).setZero();
      k.col(d).setZero();
      k(d, d) = 1.0;
      b.row(d).setZero();
    }
  }
  for (std::uint32_t m : members) slot[m] = -1;

  LocalSolution sol;
  Eigen::MatrixXd x;
  sol.singular = solve_dense(k, b, x);
  sol.fluctuation = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(members.size()), 3);
  for (Eigen::Index m = 0; m < static_cast<Eigen::Index>(members.size()); ++m) {
    for (Eigen::Index d = 0; d < nd; ++d) sol.fluctuation.row(3 * m + d) = x.row(nd * m + d);
  }
  sol.members = std::move(members);
  return sol;
}

ContactFluctuation contact_fluctuation(const LocalContext& ctx, const LocalSolution& sol,
                                       std::size_t c, int strain) {
  const std::uint32_t p = ctx.net.p[c], q = ctx.net.q[c];
  const int ip = sol.member_index(p), iq = sol.member_index(q);
  const auto value = [&](int member, int d) {
    return member < 0 ? 0.0 : sol.fluctuation(3 * member + d, strain);
  };
  const core::Vec2 dv{value(iq, 0) - value(ip, 0), value(iq, 1) - value(ip, 1)};
  const core::Vec2 n = ctx.net.normal(c), t = core::perp(n);
  ContactFluctuation f;
  f.n = core::dot(dv, n);
  f.t_u = core::dot(dv, t);
  f.t_w = -(ctx.particles.radius[q] * value(iq, 2) + ctx.particles.radius[p] * value(ip, 2));
  return f;
}

}  // namespace granmod::theory
