#include "granmod/theory/predictions.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <span>
#include <vector>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/elasticity/stiffness.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/theory/subassembly.hpp"

namespace granmod::theory {

namespace {

/// Fluctuation parts at every contact for the three unit strains xx, yy, xy.
struct UnitFluctuations {
  std::array<std::vector<double>, 3> n, t_u, t_w;
  explicit UnitFluctuations(std::size_t contacts) {
    for (auto* v : {&n, &t_u, &t_w}) {
      for (auto& a : *v) a.assign(contacts, 0.0);
    }
  }
};

void validate(const TheoryInput& in) {
  if (!(in.kn > 0.0) || !std::isfinite(in.kn)) {
    throw InputError(fmt::format("kn must be positive, got {}", in.kn));
  }
  if (!(in.kt >= 0.0) || !std::isfinite(in.kt)) {
    throw InputError(fmt::format("kt must be non-negative, got {}", in.kt));
  }
  if (in.network.size() == 0) throw ComputeError("the load-bearing network has no contacts");
}

/// The response to strain `e` = sum_j weight_j * unit strain j, from the unit fluctuations.
PredictedResponse response(const TheoryInput& in, const UnitFluctuations& u,
                           const std::array<double, 3>& weight) {
  const packing::ContactNetwork& net = in.network;
  const std::size_t nc = net.size();
  core::Mat2 e;
  const std::array<core::Mat2, 3> unit = elasticity::unit_strains();
  for (std::size_t j = 0; j < 3; ++j) e += weight[j] * unit[j];
  PredictedResponse r;
  for (auto* v : {&r.dn, &r.dt, &r.fluct_n, &r.fluct_t_u, &r.fluct_t_w, &r.fx, &r.fy}) {
    v->assign(nc, 0.0);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    for (std::size_t j = 0; j < 3; ++j) {
      r.fluct_n[c] += weight[j] * u.n[j][c];
      r.fluct_t_u[c] += weight[j] * u.t_u[j][c];
      r.fluct_t_w[c] += weight[j] * u.t_w[j][c];
    }
    const core::Vec2 n = net.normal(c), t = core::perp(n), el = e * net.branch(c);
    r.dn[c] = core::dot(el, n) + r.fluct_n[c];
    r.dt[c] = core::dot(el, t) + r.fluct_t_u[c] + r.fluct_t_w[c];
    const core::Vec2 f = (in.kn * r.dn[c]) * n + (in.kt * r.dt[c]) * t;  // DESIGN.md section 2
    r.fx[c] = f.x;
    r.fy[c] = f.y;
  }
  r.stress = packing::love_weber_stress(in.packing.cell.area(), net, r.fx, r.fy);
  return r;
}

TheoryResult finish(const TheoryInput& in, const UnitFluctuations& u, std::string method) {
  TheoryResult res;
  res.method = std::move(method);
  for (std::size_t j = 0; j < 3; ++j) {
    std::array<double, 3> w{};
    w[j] = 1.0;
    const PredictedResponse r = response(in, u, w);
    res.voigt[0][j] = r.stress.sigma.xx;
    res.voigt[1][j] = r.stress.sigma.yy;
    res.voigt[2][j] = r.stress.sigma.xy;
  }
  res.K = elasticity::bulk_modulus(res.voigt);
  res.G = elasticity::shear_modulus(res.voigt);
  res.G_avg = elasticity::shear_modulus_avg(res.voigt);
  res.isotropic = response(in, u, {1.0, 1.0, 0.0});
  res.shear = response(in, u, {1.0, -1.0, 0.0});
  return res;
}

/// What the subassembly methods share: the checked input, the adjacency and the local context.
struct MethodSetup {
  MethodSetup(const TheoryInput& in, int shells)
      : adjacency((check(in, shells), in.network)),
        ctx{in.network, in.packing.particles, adjacency, {in.kn, in.kt}, in.kt > 0.0} {}
  MethodSetup(const MethodSetup&) = delete;
  MethodSetup& operator=(const MethodSetup&) = delete;

  static void check(const TheoryInput& in, int shells) {
    validate(in);
    if (shells < 0) throw InputError(fmt::format("shell count must be >= 0, got {}", shells));
  }

  packing::Adjacency adjacency;
  LocalContext ctx;
};

/// The largest subassembly solved densely (3 unknowns per particle: 6000 x 6000, 288 MB).
constexpr std::size_t kMaxMembers = 2000;
/// Subassemblies of more than half of the network but not all of it are nearly the exact
/// problem, solved densely once per seed: refused beyond this many operations (minutes).
constexpr double kMaxNearlyWholeOperations = 1e11;

/// The subassemblies of one method: a seed whose shells reach the whole load-bearing network
/// gets the one solution of the whole network (the exact response), solved once; the others
/// are solved one by one. The sizes are checked before any solve, so that the cost is bounded.
class Subassemblies {
 public:
  /// seeds(k, out) writes the seeds of subassembly k (k < count; none: no subassembly).
  template <class Seeds>
  Subassemblies(const LocalContext& ctx, std::size_t count, int shells, const char* method,
                Seeds&& seeds)
      : ctx_(ctx), shells_(shells) {
    const std::size_t n = ctx.adjacency.num_particles();
    std::vector<std::uint32_t> all;
    for (std::size_t i = 0; i < n; ++i) {
      if (ctx.adjacency.degree(i) > 0) all.push_back(static_cast<std::uint32_t>(i));
    }
    whole_size_ = all.size();
    if (shells == 0) return;
    LocalScratch scratch(n);
    std::size_t largest = 0;
    double operations = 0.0;  // of the dense factorisations of the partial subassemblies
    std::vector<std::uint32_t> seed;
    std::size_t used = 0;
    for (std::size_t k = 0; k < count; ++k) {
      seeds(k, seed);
      if (seed.empty()) continue;  // not load-bearing
      ++used;
      const std::size_t m = shell_members(ctx, seed, shells, scratch).size();
      if (m == whole_size_) {
        any_whole_ = true;
      } else {
        largest = std::max(largest, m);
        operations += std::pow(3.0 * static_cast<double>(m), 3.0) / 3.0;
      }
    }
    const std::size_t biggest = std::max(largest, any_whole_ ? whole_size_ : 0);
    if (biggest > kMaxMembers) {
      throw InputError(fmt::format(
          "{}:{}: subassemblies of up to {} particles (dense local systems of at most {}); use "
          "fewer shells",
          method, shells, biggest, kMaxMembers));
    }
    if (2 * largest > whole_size_ && operations > kMaxNearlyWholeOperations) {
      throw InputError(fmt::format(
          "{}:{}: subassemblies of up to {} of the {} load-bearing particles but not all, nearly "
          "the whole network solved densely for each of {} seeds (about {:.1e} operations); use "
          "fewer shells, more (to hold the whole network), or the method 'exact'",
          method, shells, largest, whole_size_, used, operations));
    }
    if (any_whole_) whole_ = solve_subassembly(ctx, std::move(all), scratch);
  }

  /// The solution of the subassembly of these seeds (the shared one of the whole network).
  const LocalSolution& solve(std::span<const std::uint32_t> seeds, LocalScratch& scratch,
                             LocalSolution& own) const {
    std::vector<std::uint32_t> members = shell_members(ctx_, seeds, shells_, scratch);
    if (any_whole_ && members.size() == whole_size_) return whole_;
    own = solve_subassembly(ctx_, std::move(members), scratch);
    return own;
  }
  bool is_whole(const LocalSolution& sol) const { return any_whole_ && &sol == &whole_; }

 private:
  const LocalContext& ctx_;
  int shells_;
  std::size_t whole_size_ = 0;
  bool any_whole_ = false;
  LocalSolution whole_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TheoryResult uniform_strain(const TheoryInput& input) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(input);
  TheoryResult res = finish(input, UnitFluctuations(input.network.size()), "uniform");
  res.seconds = seconds_since(t0);
  return res;
}

TheoryResult particle_fluctuation(const TheoryInput& input, int shells) {
  const auto t0 = std::chrono::steady_clock::now();
  const MethodSetup setup(input, shells);
  const packing::ContactNetwork& net = input.network;
  const packing::Adjacency& adjacency = setup.adjacency;
  const LocalContext& ctx = setup.ctx;
  const std::size_t n = net.num_particles, nc = net.size();
  // The view of each contact from p (index 0) and from q (index 1), per unit strain.
  std::array<UnitFluctuations, 2> views{UnitFluctuations(nc), UnitFluctuations(nc)};
  const Subassemblies subs(ctx, n, shells, "shell", [&](std::size_t a, auto& seeds) {
    seeds.clear();
    if (adjacency.degree(a) > 0) seeds.push_back(static_cast<std::uint32_t>(a));
  });
  // integer sums: thread-count independent
  std::size_t systems = 0, singular = 0, members = 0, whole = 0;
#pragma omp parallel reduction(+ : systems, singular, members, whole)
  {
    LocalScratch scratch(n);
    LocalSolution own;
#pragma omp for schedule(dynamic, 64)
    for (std::size_t a = 0; a < n; ++a) {
      if (adjacency.degree(a) == 0) continue;  // not load-bearing
      const std::uint32_t centre = static_cast<std::uint32_t>(a);
      const LocalSolution& sol = subs.solve({&centre, 1}, scratch, own);
      ++systems;
      singular += sol.singular ? 1 : 0;
      members += sol.members.size();
      whole += subs.is_whole(sol) ? 1u : 0u;
      for (std::uint32_t c : adjacency.contacts_of(a)) {
        const int side = net.p[c] == a ? 0 : 1;
        for (int j = 0; j < 3; ++j) {
          const ContactFluctuation f = contact_fluctuation(ctx, sol, c, j);
          const auto js = static_cast<std::size_t>(j);
          views[static_cast<std::size_t>(side)].n[js][c] = f.n;
          views[static_cast<std::size_t>(side)].t_u[js][c] = f.t_u;
          views[static_cast<std::size_t>(side)].t_w[js][c] = f.t_w;
        }
      }
    }
  }
  // Each view with weight 1/2: the stress and the coefficients are linear in the fluctuation.
  UnitFluctuations mean(nc);
  for (std::size_t j = 0; j < 3; ++j) {
    for (std::size_t c = 0; c < nc; ++c) {
      mean.n[j][c] = 0.5 * (views[0].n[j][c] + views[1].n[j][c]);
      mean.t_u[j][c] = 0.5 * (views[0].t_u[j][c] + views[1].t_u[j][c]);
      mean.t_w[j][c] = 0.5 * (views[0].t_w[j][c] + views[1].t_w[j][c]);
    }
  }
  TheoryResult res = finish(input, mean, shells == 0 ? "1pf" : fmt::format("shell_{}", shells));
  res.local_systems = systems;
  res.singular_systems = singular;
  res.whole_network_systems = whole;
  res.mean_members =
      systems > 0 ? static_cast<double>(members) / static_cast<double>(systems) : 0.0;
  res.seconds = seconds_since(t0);
  return res;
}

TheoryResult pair_fluctuation(const TheoryInput& input, int shells) {
  const auto t0 = std::chrono::steady_clock::now();
  const MethodSetup setup(input, shells);
  const packing::ContactNetwork& net = input.network;
  const LocalContext& ctx = setup.ctx;
  const std::size_t n = net.num_particles, nc = net.size();
  UnitFluctuations u(nc);
  const Subassemblies subs(ctx, nc, shells, "pair_shell", [&](std::size_t c, auto& seeds) {
    seeds.assign({net.p[c], net.q[c]});
  });
  std::size_t singular = 0, members = 0, whole = 0;
#pragma omp parallel reduction(+ : singular, members, whole)
  {
    LocalScratch scratch(n);
    LocalSolution own;
#pragma omp for schedule(dynamic, 64)
    for (std::size_t c = 0; c < nc; ++c) {
      const std::array<std::uint32_t, 2> seeds{net.p[c], net.q[c]};
      const LocalSolution& sol = subs.solve(seeds, scratch, own);
      singular += sol.singular ? 1 : 0;
      members += sol.members.size();
      whole += subs.is_whole(sol) ? 1u : 0u;
      for (int j = 0; j < 3; ++j) {
        const ContactFluctuation f = contact_fluctuation(ctx, sol, c, j);
        const auto js = static_cast<std::size_t>(j);
        u.n[js][c] = f.n;
        u.t_u[js][c] = f.t_u;
        u.t_w[js][c] = f.t_w;
      }
    }
  }
  TheoryResult res = finish(input, u, shells == 0 ? "pf" : fmt::format("pair_shell_{}", shells));
  res.local_systems = nc;
  res.singular_systems = singular;
  res.whole_network_systems = whole;
  res.mean_members = nc > 0 ? static_cast<double>(members) / static_cast<double>(nc) : 0.0;
  res.seconds = seconds_since(t0);
  return res;
}

packing::ContactNetwork load_bearing_network(const packing::ContactNetwork& contacts, double kt) {
  return packing::load_bearing_network(contacts,
                                       packing::remove_rattlers(contacts, kt > 0.0 ? 2 : 3));
}

IsotropicUniformStrain isotropic_uniform_strain(const packing::GeometryStats& stats, double kn,
                                                double kt) {
  // n_S Gamma = 2 Nc / S; mean(l^2) from the load-bearing contacts.
  const double ns_gamma = 2.0 * static_cast<double>(stats.load_bearing_contacts) / stats.area;
  const double mean_l2 =
      stats.branch_sq_mean_over_diameter_sq * stats.mean_diameter * stats.mean_diameter;
  return {kn * ns_gamma * mean_l2 / 8.0, kn * ns_gamma * (1.0 + kt / kn) * mean_l2 / 16.0};
}

}  // namespace granmod::theory
