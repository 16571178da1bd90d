#pragma once
// Equilibrium of a subassembly (DESIGN.md section 2, "Particle fluctuation", "Pair
// fluctuation", "Shell fluctuation"): the member particles fluctuate, every other particle moves
// with the average strain. The members' force and moment balance, K_S a = b(E), is assembled from
// the bonded contact blocks of elasticity::BondedLinearLaw (the one contact law): a contact
// between two members contributes its full 6x6 block, a contact to a non-member only the member's
// 3x3 part, since the non-member's fluctuation is zero. Solved densely for the three unit
// strains at once.
//
// Singular systems (kt = 0 with rotations kept, degenerate geometry) are solved by the
// pseudo-inverse (eigen-decomposition, modes below 1e-10 of the largest eigenvalue dropped):
// the minimum-norm fluctuation, which leaves the unconstrained modes at the affine motion. They
// are counted. A subassembly without any contact to a non-member (it covers the whole network)
// has its translations fixed by pinning its first member.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "granmod/elasticity/contact_law.hpp"
#include "granmod/packing/adjacency.hpp"

namespace granmod::theory {

/// What every local solve needs; built once per method call.
struct LocalContext {
  const packing::ContactNetwork& net;  // load-bearing contacts
  const packing::Particles& particles;
  const packing::Adjacency& adjacency;
  elasticity::BondedLinearLaw law;
  bool rotations = true;  // false when kt = 0: two unknowns per particle
};

/// Solution of one subassembly for the three unit strains (xx, yy, xy).
struct LocalSolution {
  std::vector<std::uint32_t> members;
  Eigen::MatrixXd fluctuation;  // rows: 3 per member (v_x, v_y, w), columns: unit strains
  bool singular = false;
  /// Position of particle i among the members, or -1.
  int member_index(std::uint32_t i) const;
};

/// Scratch space of one thread (member lookup), reset after each solve.
class LocalScratch {
 public:
  explicit LocalScratch(std::size_t particles) : slot_(particles, -1) {}
  std::vector<std::int32_t>& slots() { return slot_; }

 private:
  std::vector<std::int32_t> slot_;
};

/// Solves the subassembly with the given members.
LocalSolution solve_subassembly(const LocalContext& ctx, std::vector<std::uint32_t> members,
                                LocalScratch& scratch);

/// Members within `shells` contact shells of the seeds (shells = 0: the seeds only).
std::vector<std::uint32_t> shell_members(const LocalContext& ctx,
                                         std::span<const std::uint32_t> seeds, int shells,
                                         LocalScratch& scratch);

/// Fluctuation parts (d~_n, d~_t^u, d~_t^w) at contact c for unit strain j from a local
/// solution (non-members have zero fluctuation).
struct ContactFluctuation {
  double n = 0.0, t_u = 0.0, t_w = 0.0;
};
ContactFluctuation contact_fluctuation(const LocalContext& ctx, const LocalSolution& sol,
                                       std::size_t c, int strain);

}  // namespace granmod::theory
