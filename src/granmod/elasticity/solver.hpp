#pragma once
// One interface for the symmetric positive definite solves (DESIGN.md section 5): analyse,
// factorise, check info(), solve. CHOLMOD's supernodal LL^T with a fill-reducing ordering is
// the default; Eigen's SimplicialLDLT is the fallback; a dense LDLT checks small systems.
// Every solver reports the ratio of its smallest to its largest pivot (the floppy-mode test).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace granmod::elasticity {

enum class SolverKind { cholmod, simplicial_ldlt, dense };

/// "cholmod", "simplicial_ldlt" or "dense"; parse_solver_kind throws InputError otherwise.
const char* solver_name(SolverKind kind);
SolverKind parse_solver_kind(const std::string& name);

/// Fill-reducing orderings of the CHOLMOD solver. `given`: the permutation passed to analyse()
/// (e.g. a nested dissection of the particle graph expanded to its unknowns, stiffness.hpp).
enum class Ordering { given, amd, metis, nesdis, cholmod_default, natural };
const char* ordering_name(Ordering ordering);
Ordering parse_ordering(const std::string& name);

// Defaults chosen by measurement (docs/theory.md, "Performance": 50,000-disk packing at
// Gamma_lb = 5, kt/kn = 0.5, process CPU time on the shared 2-core machine): METIS on the
// particle graph (`given`, with ModuliOptions::particle_graph_ordering = metis) needs half the
// flops of AMD on the matrix (5.9 against 11.0 GFlop) and 16% less memory for L, and the whole
// computation took less CPU time in 5 of 6 paired runs (1.7-2.5 s against 2.0-3.9 s); METIS on
// the matrix gives the same fill for twice the ordering time, NESDIS orders slower still for
// the same fill, and simplicial LDL^T factorises 5-9x slower than supernodal LL^T. A caller of
// analyse() without a permutation gets AMD.
struct SolverSettings {
  Ordering ordering = Ordering::given;
  bool supernodal = true;  // CHOLMOD: supernodal LL^T, else simplicial LDL^T
};

/// What the last analyse() and factorise() produced (CHOLMOD only; zero otherwise).
struct FactorStats {
  double factor_nonzeros = 0.0;  // nnz(L) of the ordering ("pure", without amalgamation zeros)
  double flops = 0.0;            // LL^T flop count of the ordering
  std::string ordering;          // the one CHOLMOD used
  bool supernodal = false;
  double rcond_s = 0.0;  // time of the pivot-ratio check (cholmod_rcond)
};

class SpdSolver {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  virtual ~SpdSolver() = default;
  /// Symbolic analysis (ordering) of the lower triangle `lower`. `perm` (one entry per row:
  /// perm[k] is the unknown eliminated k-th) is used with Ordering::given; empty: AMD instead.
  virtual void analyse(const Matrix& lower, const std::vector<int>& perm) = 0;
  void analyse(const Matrix& lower) { analyse(lower, {}); }
  /// Numeric factorisation; analyse() must have seen the same pattern.
  virtual void factorise(const Matrix& lower) = 0;
  /// Success, or NumericalIssue when the matrix is not positive definite.
  virtual Eigen::ComputationInfo info() const = 0;
  /// Solves for every column of `rhs` at once.
  virtual Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const = 0;
  /// Smallest over largest pivot of the factorisation (<= 0 when indefinite).
  virtual double pivot_ratio() const = 0;
  virtual SolverKind kind() const = 0;
  virtual FactorStats stats() const { return {}; }
};

std::unique_ptr<SpdSolver> make_solver(SolverKind kind, const SolverSettings& settings = {});

}  // namespace granmod::elasticity
