#pragma once
// One interface for the symmetric positive definite solves (DESIGN.md section 5): analyse,
// factorise, check info(), solve. CHOLMOD's supernodal LL^T with its fill-reducing ordering is
// the default; Eigen's SimplicialLDLT is the fallback; a dense LDLT checks small systems.
// Every solver reports the ratio of its smallest to its largest pivot (the floppy-mode test).
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace granmod::elasticity {

enum class SolverKind { cholmod, simplicial_ldlt, dense };

/// "cholmod", "simplicial_ldlt" or "dense"; parse_solver_kind throws InputError otherwise.
const char* solver_name(SolverKind kind);
SolverKind parse_solver_kind(const std::string& name);

class SpdSolver {
 public:
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  virtual ~SpdSolver() = default;
  /// Symbolic analysis (ordering) of the lower triangle `lower`.
  virtual void analyse(const Matrix& lower) = 0;
  /// Numeric factorisation; analyse() must have seen the same pattern.
  virtual void factorise(const Matrix& lower) = 0;
  /// Success, or NumericalIssue when the matrix is not positive definite.
  virtual Eigen::ComputationInfo info() const = 0;
  virtual Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const = 0;
  /// Smallest over largest pivot of the factorisation (<= 0 when indefinite).
  virtual double pivot_ratio() const = 0;
  virtual SolverKind kind() const = 0;
};

std::unique_ptr<SpdSolver> make_solver(SolverKind kind);

}  // namespace granmod::elasticity
