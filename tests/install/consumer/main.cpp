// The exact moduli of a triangular lattice through the installed library: uniform strain is exact
// there (K = sqrt(3) kn / 2 for bonds of length 1): printed for the install test.
#include <cstdio>

#include "granmod/elasticity/linear_response.hpp"
#include "granmod/packing/lattice.hpp"
#include "granmod/version.hpp"

int main() {
  const granmod::packing::Packing lattice = granmod::packing::triangular_lattice(8, 8, 1.0, 1e-6);
  granmod::elasticity::ModuliOptions options;
  options.kt = 0.5;
  const granmod::elasticity::ModuliResult r = granmod::elasticity::compute_moduli(lattice, options);
  std::printf("granmod %s K %.12f G %.12f\n", granmod::version, r.K, r.G);
  return 0;
}
