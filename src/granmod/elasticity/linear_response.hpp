#pragma once
// Exact linear response of a bonded contact network (DESIGN.md section 2, "Exact linear
// response"; docs/theory.md): the fluctuations (v, w) that balance every force and moment under
// each unit strain, the Voigt stiffness from the Love-Weber stress increments, K, G, G_avg and
// the per-contact relative displacements with their fluctuation parts. Tension positive.
//
// Without prestress the stress increment is (1/S) sum f (x) l. With `prestress` the prepared
// normal forces f0 = -kn overlap are kept and the moduli are the increments of the Cauchy stress
// of unbonded overlap springs: geometric stiffness f0/|l| across each contact, and
// d sigma = -tr(E) sigma0 + (1/S) sum (df (x) l + f0 (x) dl) (current area, turned normals,
// changed branch vectors).
#include <cstddef>
#include <memory>
#include <vector>

#include "granmod/elasticity/floppy.hpp"
#include "granmod/elasticity/solver.hpp"
#include "granmod/elasticity/voigt.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/packing/stress.hpp"

namespace granmod::elasticity {

struct ModuliOptions {
  double kn = 1.0;
  double kt = 0.0;
  bool prestress = false;
  SolverKind solver = SolverKind::cholmod;
  SolverSettings solver_settings;  // CHOLMOD: ordering, supernodal or simplicial
  // With solver_settings.ordering == Ordering::given: the method applied to the particle graph
  // (ordering.hpp).
  Ordering particle_graph_ordering = Ordering::metis;
  double floppy_tolerance = 1e-10;  // pivots below this times the largest are zero modes
};

/// Keeps the solver and its symbolic analysis between calls: a call whose stiffness matrix has
/// the pattern of the previous one (same packing and contacts, any kn, kt > 0 and prestress) and
/// the same solver options skips the ordering and the analysis.
struct ModuliWorkspace {
  std::unique_ptr<SpdSolver> solver;
  SolverKind kind = SolverKind::cholmod;
  SolverSettings settings;
  Ordering particle_graph_ordering = Ordering::metis;
  std::vector<int> outer, inner;  // pattern the analysis belongs to
  std::size_t reuses = 0;         // calls that reused the analysis
};

/// The response to one applied strain E (linear: scale by eps_0 as needed).
struct LoadResponse {
  core::Mat2 strain;
  // Per particle (all particles, zero for rattlers); the mean translation of the load-bearing
  // particles is removed.
  std::vector<double> vx, vy, w;
  // Per load-bearing contact (the order of ModuliResult::network).
  std::vector<double> dn, dt;                         // total relative displacement
  std::vector<double> fluct_n, fluct_t_u, fluct_t_w;  // d~_n, (v^q - v^p).t, -(R^q w^q + R^p w^p)
  std::vector<double> fx, fy;                         // force (increment) on p from q
  packing::StressSum stress;                          // stress increment
  // max |sum of forces| on a particle / F and max |sum of moments| / (F max R), with F the
  // largest of the contact forces |f| and the affine normal forces kn |n.E l|.
  double residual_force = 0.0;
  double residual_moment = 0.0;
};

struct ModuliTimings {
  // analyse_s: the fill-reducing ordering and the symbolic analysis (0 when reused);
  // factorise_s includes the pivot-ratio check (FactorStats::rcond_s of `factor`).
  double assemble_s = 0.0, analyse_s = 0.0, factorise_s = 0.0, solve_s = 0.0, post_s = 0.0;
  double ordering_s = 0.0;  // the particle-graph ordering, part of analyse_s
  // A network with mechanisms: the shifted factorisation, the zero modes, the refined and
  // minimum-norm solution (0 for a rigid network; solve_s is then 0).
  double mechanisms_s = 0.0;
  double total() const {
    return assemble_s + analyse_s + factorise_s + solve_s + mechanisms_s + post_s;
  }
};

struct ModuliResult {
  double kn = 0.0, kt = 0.0;
  bool prestress = false;
  SolverKind solver = SolverKind::cholmod;
  Voigt voigt{};  // C_ij, i,j in (xx, yy, xy), engineering shear
  double K = 0.0, G = 0.0, G_avg = 0.0;
  double anisotropy = 0.0;              // elasticity::anisotropy(voigt)
  double voigt_asymmetry = 0.0;         // |C - C^T| / |C|
  packing::RattlerMask mask;            // by the rule of DESIGN.md (2 contacts if kt > 0, else 3)
  packing::ContactNetwork network;      // the load-bearing contacts
  std::vector<double> prestress_force;  // f0 per load-bearing contact (empty without)
  // With prestress: how far the prepared state is from a frictionless equilibrium
  // (packing::overlap_force_imbalance of `network`; docs/theory.md section 4). 0 without.
  double prestress_imbalance = 0.0;
  LoadResponse isotropic;  // E = diag(1, 1)
  LoadResponse shear;      // E = diag(1, -1)
  std::size_t dofs = 0, nonzeros = 0;
  FactorStats factor;        // nnz(L), flops and the ordering of the factorisation
  double pivot_ratio = 0.0;  // smallest / largest pivot (of K; <= 0 when it failed)
  // Mechanisms of the load-bearing network (DESIGN.md section 2): zero modes of the stiffness.
  // They change no contact force, so C, K, G and every per-contact field are those of any
  // solution; (v, w) are the minimum-norm one. mechanisms.modes == 0 for a rigid network.
  FloppyReport mechanisms;
  double solve_residual = 0.0;                         // |K X - B| / |B| of the three unit loads
  double residual_force = 0.0, residual_moment = 0.0;  // worst of isotropic, shear, xy
  ModuliTimings timings;                               // wall clock
  ModuliTimings cpu_timings;  // process CPU time (all threads), steadier on a loaded machine
};

/// Exact moduli of `packing` with the contact network `contacts` (every pair with positive
/// overlap, e.g. packing::find_contacts), also of a network with mechanisms. Throws InputError
/// on invalid options, FloppyNetworkError (a ComputeError) for an unstable prestressed state or
/// a load that excites a zero mode of the prestressed stiffness.
/// `workspace` (optional) keeps the analysis for the next call.
ModuliResult compute_moduli(const packing::Packing& packing,
                            const packing::ContactNetwork& contacts, const ModuliOptions& options,
                            ModuliWorkspace* workspace = nullptr);
ModuliResult compute_moduli(const packing::Packing& packing, const ModuliOptions& options);

}  // namespace granmod::elasticity
