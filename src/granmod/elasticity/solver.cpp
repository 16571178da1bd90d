#include "granmod/elasticity/solver.hpp"

#include <algorithm>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "granmod/core/error.hpp"

namespace granmod::elasticity {

const char* solver_name(SolverKind kind) {
  switch (kind) {
    case SolverKind::cholmod:
      return "cholmod";
    case SolverKind::simplicial_ldlt:
      return "simplicial_ldlt";
    case SolverKind::dense:
      return "dense";
  }
  return "unknown";
}

SolverKind parse_solver_kind(const std::string& name) {
  if (name == "cholmod") return SolverKind::cholmod;
  if (name == "simplicial_ldlt") return SolverKind::simplicial_ldlt;
  if (name == "dense") return SolverKind::dense;
  throw InputError("unknown solver '" + name + "' (expected cholmod, simplicial_ldlt or dense)");
}

namespace {

using Matrix = SpdSolver::Matrix;

double pivot_ratio_of(const Eigen::VectorXd& d) {
  if (d.size() == 0) return 1.0;
  const double hi = d.maxCoeff();
  return hi > 0.0 ? d.minCoeff() / hi : -1.0;
}

// Exposes CHOLMOD's factor so that cholmod_rcond can read the diagonal of L.
class SupernodalLlt : public Eigen::CholmodSupernodalLLT<Matrix, Eigen::Lower> {
 public:
  double rcond() { return m_cholmodFactor ? cholmod_rcond(m_cholmodFactor, &cholmod()) : 0.0; }
};

class CholmodSolver final : public SpdSolver {
 public:
  CholmodSolver() {
    llt_.cholmod().print = 0;  // the library never prints
    // AMD only: CHOLMOD's default also tries METIS when AMD's fill is large, which costs more
    // than it saves on these 2D networks (measured: 50k disks, AMD 1.9 GFlop, METIS 1.2 GFlop
    // but a 3x slower analysis).
    llt_.cholmod().nmethods = 1;
    llt_.cholmod().method[0].ordering = CHOLMOD_AMD;
    llt_.cholmod().postorder = 1;
  }
  void analyse(const Matrix& lower) override { llt_.analyzePattern(lower); }
  void factorise(const Matrix& lower) override {
    llt_.factorize(lower);
    // cholmod_rcond is (min diag L / max diag L)^2, the pivot ratio of LDL^T.
    ratio_ = llt_.info() == Eigen::Success ? llt_.rcond() : -1.0;
  }
  Eigen::ComputationInfo info() const override { return llt_.info(); }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override { return llt_.solve(rhs); }
  double pivot_ratio() const override { return ratio_; }
  SolverKind kind() const override { return SolverKind::cholmod; }

 private:
  SupernodalLlt llt_;
  double ratio_ = 0.0;
};

class SimplicialSolver final : public SpdSolver {
 public:
  void analyse(const Matrix& lower) override { ldlt_.analyzePattern(lower); }
  void factorise(const Matrix& lower) override {
    ldlt_.factorize(lower);
    ratio_ = ldlt_.info() == Eigen::Success ? pivot_ratio_of(ldlt_.vectorD()) : -1.0;
  }
  Eigen::ComputationInfo info() const override {
    return ldlt_.info() == Eigen::Success && ratio_ > 0.0 ? Eigen::Success : Eigen::NumericalIssue;
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override { return ldlt_.solve(rhs); }
  double pivot_ratio() const override { return ratio_; }
  SolverKind kind() const override { return SolverKind::simplicial_ldlt; }

 private:
  Eigen::SimplicialLDLT<Matrix, Eigen::Lower> ldlt_;
  double ratio_ = 0.0;
};

class DenseSolver final : public SpdSolver {
 public:
  void analyse(const Matrix&) override {}
  void factorise(const Matrix& lower) override {
    const Matrix full = lower.selfadjointView<Eigen::Lower>();
    ldlt_.compute(Eigen::MatrixXd(full));
    ratio_ = ldlt_.info() == Eigen::Success ? pivot_ratio_of(ldlt_.vectorD()) : -1.0;
  }
  Eigen::ComputationInfo info() const override {
    return ldlt_.info() == Eigen::Success && ratio_ > 0.0 ? Eigen::Success : Eigen::NumericalIssue;
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override { return ldlt_.solve(rhs); }
  double pivot_ratio() const override { return ratio_; }
  SolverKind kind() const override { return SolverKind::dense; }

 private:
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  double ratio_ = 0.0;
};

}  // namespace

std::unique_ptr<SpdSolver> make_solver(SolverKind kind) {
  switch (kind) {
    case SolverKind::cholmod:
      return std::make_unique<CholmodSolver>();
    case SolverKind::simplicial_ldlt:
      return std::make_unique<SimplicialSolver>();
    case SolverKind::dense:
      return std::make_unique<DenseSolver>();
  }
  throw InputError("unknown solver kind");
}

}  // namespace granmod::elasticity
