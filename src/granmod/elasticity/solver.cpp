#include "granmod/elasticity/solver.hpp"

#include <algorithm>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <mutex>

#include <sys/mman.h>

#include <cholmod.h>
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

const char* ordering_name(Ordering o) {
  switch (o) {
    case Ordering::given:
      return "given";
    case Ordering::amd:
      return "amd";
    case Ordering::metis:
      return "metis";
    case Ordering::nesdis:
      return "nesdis";
    case Ordering::cholmod_default:
      return "cholmod_default";
    case Ordering::natural:
      return "natural";
  }
  return "unknown";
}

Ordering parse_ordering(const std::string& name) {
  for (Ordering o : {Ordering::given, Ordering::amd, Ordering::metis, Ordering::nesdis,
                     Ordering::cholmod_default, Ordering::natural}) {
    if (name == ordering_name(o)) return o;
  }
  throw InputError("unknown ordering '" + name +
                   "' (expected given, amd, metis, nesdis, cholmod_default or natural)");
}

namespace {

using Matrix = SpdSolver::Matrix;

double pivot_ratio_of(const Eigen::VectorXd& d) {
  if (d.size() == 0) return 1.0;
  const double hi = d.maxCoeff();
  return hi > 0.0 ? d.minCoeff() / hi : -1.0;
}

// CHOLMOD's large blocks (the factor: 100 MB at 50,000 disks) are page-faulted in on first
// touch, a few microseconds per 4 kB page on the development VM, and transparent huge pages are
// given only on request there (THP "madvise"). Asking for them on blocks of 4 MB and more (the
// SuiteSparse_config allocator hook; free and realloc stay the C library's) cut the CPU time of
// the 50,000-disk computation by a quarter (1.66 and 1.73 s to 1.22 and 1.32 s, factorisation
// 1.10-1.20 s to 0.79-0.85 s; glibc.malloc.hugetlb=1 gave the same), docs/theory.md.
constexpr std::size_t kHugeBlock = std::size_t{4} << 20;

void advise_huge_pages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  if (!p || bytes < kHugeBlock) return;
  constexpr std::uintptr_t kPage = std::uintptr_t{2} << 20;
  const auto start = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t begin = (start + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t end = (start + bytes) & ~(kPage - 1);
  if (end > begin) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): the aligned address inside the block
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  }
#else
  (void)p;
  (void)bytes;
#endif
}

extern "C" void* granmod_cholmod_malloc(std::size_t bytes) {
  void* p = std::malloc(bytes);
  advise_huge_pages(p, bytes);
  return p;
}

extern "C" void* granmod_cholmod_calloc(std::size_t n, std::size_t size) {
  void* p = std::calloc(n, size);
  if (p) advise_huge_pages(p, n * size);  // no overflow: calloc succeeded
  return p;
}

void install_cholmod_allocator() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = granmod_cholmod_malloc;
    SuiteSparse_config.calloc_func = granmod_cholmod_calloc;
  });
}

cholmod_sparse view_lower(const Matrix& lower) {
  cholmod_sparse a{};
  a.nrow = static_cast<std::size_t>(lower.rows());
  a.ncol = static_cast<std::size_t>(lower.cols());
  a.nzmax = static_cast<std::size_t>(lower.nonZeros());
  a.p = const_cast<int*>(lower.outerIndexPtr());
  a.i = const_cast<int*>(lower.innerIndexPtr());
  a.x = const_cast<double*>(lower.valuePtr());
  a.stype = -1;  // lower triangle of a symmetric matrix
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

int cholmod_ordering(Ordering o) {
  switch (o) {
    case Ordering::given:
      return CHOLMOD_GIVEN;
    case Ordering::amd:
      return CHOLMOD_AMD;
    case Ordering::metis:
      return CHOLMOD_METIS;
    case Ordering::nesdis:
      return CHOLMOD_NESDIS;
    case Ordering::natural:
      return CHOLMOD_NATURAL;
    case Ordering::cholmod_default:
      break;
  }
  return -1;
}

const char* cholmod_ordering_name(int o) {
  switch (o) {
    case CHOLMOD_NATURAL:
      return "natural";
    case CHOLMOD_GIVEN:
      return "given";
    case CHOLMOD_AMD:
      return "amd";
    case CHOLMOD_METIS:
      return "metis";
    case CHOLMOD_NESDIS:
      return "nesdis";
    case CHOLMOD_POSTORDERED:
      return "postordered";
    default:
      return "other";
  }
}

// CHOLMOD called directly: the CSC arrays of the assembled matrix are viewed, never copied, and
// the three right-hand sides go through one cholmod_solve. The supernodal factorisation runs
// its dense blocks in the BLAS (OpenBLAS on Debian; OPENBLAS_NUM_THREADS sets its threads, left
// to the user: on the shared, loaded 2-core machine 2 threads gave no gain in wall time and
// spent up to twice the CPU time, docs/theory.md "Performance").
class CholmodSolver final : public SpdSolver {
 public:
  explicit CholmodSolver(const SolverSettings& s) : settings_(s) {
    install_cholmod_allocator();
    cholmod_start(&c_);
    c_.print = 0;  // the library never prints
    c_.supernodal = s.supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    c_.postorder = 1;
  }
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;
  ~CholmodSolver() override {
    if (factor_) cholmod_free_factor(&factor_, &c_);
    cholmod_finish(&c_);
  }

  void analyse(const Matrix& lower, const std::vector<int>& perm) override {
    if (factor_) cholmod_free_factor(&factor_, &c_);
    Ordering o = settings_.ordering;
    if (o == Ordering::given && perm.size() != static_cast<std::size_t>(lower.rows())) {
      o = Ordering::amd;
    }
    if (o == Ordering::cholmod_default) {
      c_.nmethods = 0;  // AMD, then METIS when AMD's fill is large
    } else {
      c_.nmethods = 1;
      c_.method[0].ordering = cholmod_ordering(o);
    }
    cholmod_sparse a = view_lower(lower);
    int* p = o == Ordering::given ? const_cast<int*>(perm.data()) : nullptr;
    factor_ = cholmod_analyze_p(&a, p, nullptr, 0, &c_);
    if (!factor_) throw ComputeError("CHOLMOD analysis failed (out of memory?)");
    stats_.factor_nonzeros = c_.lnz;
    stats_.flops = c_.fl;
    stats_.ordering = cholmod_ordering_name(factor_->ordering);
  }

  void factorise(const Matrix& lower) override {
    if (!factor_) throw ComputeError("CHOLMOD: factorise before analyse");
    cholmod_sparse a = view_lower(lower);
    cholmod_factorize(&a, factor_, &c_);
    // Warnings such as CHOLMOD_DSMALL (a tiny pivot) leave a valid factor: the pivot ratio
    // judges it; not positive definite stops at column minor < n.
    ok_ =
        c_.status >= CHOLMOD_OK && c_.status != CHOLMOD_NOT_POSDEF && factor_->minor == factor_->n;
    stats_.supernodal = factor_->is_super != 0;
    // cholmod_rcond is (min diag L / max diag L)^2, the pivot ratio of LDL^T: one pass over the
    // diagonal, 3-20 ms of 1.7 s at 50,000 disks (the floppy-mode check costs nothing more
    // unless it fires).
    const auto t0 = std::chrono::steady_clock::now();
    ratio_ = ok_ ? cholmod_rcond(factor_, &c_) : -1.0;
    stats_.rcond_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  Eigen::ComputationInfo info() const override {
    return ok_ ? Eigen::Success : Eigen::NumericalIssue;
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override {
    cholmod_dense b{};
    b.nrow = static_cast<std::size_t>(rhs.rows());
    b.ncol = static_cast<std::size_t>(rhs.cols());
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = const_cast<double*>(rhs.data());
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor_, &b, &c_);
    if (!x) throw ComputeError("CHOLMOD solve failed (out of memory?)");
    Eigen::MatrixXd out =
        Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), rhs.rows(), rhs.cols());
    cholmod_free_dense(&x, &c_);
    return out;
  }
  double pivot_ratio() const override { return ratio_; }
  SolverKind kind() const override { return SolverKind::cholmod; }
  FactorStats stats() const override { return stats_; }

 private:
  SolverSettings settings_;
  mutable cholmod_common c_{};  // CHOLMOD's workspace (cholmod_solve takes it non-const)
  cholmod_factor* factor_ = nullptr;
  bool ok_ = false;
  double ratio_ = 0.0;
  FactorStats stats_;
};

class SimplicialSolver final : public SpdSolver {
 public:
  void analyse(const Matrix& lower, const std::vector<int>&) override {
    ldlt_.analyzePattern(lower);
  }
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
  void analyse(const Matrix&, const std::vector<int>&) override {}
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

std::unique_ptr<SpdSolver> make_solver(SolverKind kind, const SolverSettings& settings) {
  switch (kind) {
    case SolverKind::cholmod:
      return std::make_unique<CholmodSolver>(settings);
    case SolverKind::simplicial_ldlt:
      return std::make_unique<SimplicialSolver>();
    case SolverKind::dense:
      return std::make_unique<DenseSolver>();
  }
  throw InputError("unknown solver kind");
}

}  // namespace granmod::elasticity
