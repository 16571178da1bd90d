#pragma once
// The quasi-static DEM route to the moduli, as the paper measures them (section "DEM
// simulations"): bond the contacts of the prepared state (springs from zero force, or keeping
// the prepared forces with `prestress`), apply each loading path E = eps0 diag(1, 1) and
// E = eps0 diag(1, -1) as an affine map of the centres and the cell (the tangential springs take
// the affine tangential displacement t.(E l), as a deforming cell gives them in dynamics), relax
// (FIRE, or damped dynamics) until the force and moment residuals are below the tolerance, and
// take K and G from the stress increments (DESIGN.md section 2):
//   K = (dsigma11 + dsigma22) / (4 eps0),   G = (dsigma11 - dsigma22) / (4 eps0).
// With `voigt` the third path E_xy = eps0/2 gives the full Voigt stiffness too.
//
// The relaxed field of each path gives the same per-contact output as the exact route
// (LoadResponse, per unit strain): v^p = (x^p - (I + E) x^p_ref) / eps0 and w^p = (rotation^p -
// rotation^p_ref) / eps0 over the load-bearing particles (rattler rule of DESIGN.md section 2, mean
// translation removed), and on the load-bearing contacts of the prepared packing d = E l + v^q -
// v^p - (R^q w^q + R^p w^p) t with its fluctuation parts d~_n, d~_t^u, d~_t^w and the force
// increments of the linear law (BondedLinearLaw, with the geometric term under prestress).
// They differ from the exact field by O(eps0) (geometric nonlinearity) and the FIRE residual.
#include <cstdint>
#include <functional>
#include <vector>

#include "granmod/elasticity/linear_response.hpp"
#include "granmod/elasticity/voigt.hpp"
#include "granmod/packing/particles.hpp"
#include "granmod/packing/rattlers.hpp"

namespace granmod::elasticity {

/// How each loading path is relaxed: FIRE (granmod's default, Bitzek et al. 2006), or damped
/// velocity-Verlet dynamics with a viscous drag on the velocities, as in the paper and in the
/// usual quasi-static DEM scripts (LAMMPS fix viscous).
enum class Relaxation { fire, damped };

/// Where a DEM route is: called every 10 relaxation steps (the residual checks).
struct DemModuliProgress {
  const char* path = "";   // "reference" (prestress), "isotropic", "shear" or "xy"
  int path_index = 0;      // 1-based, of `paths`
  int paths = 0;           // relaxations in all
  std::int64_t steps = 0;  // steps of this relaxation so far
  double residual = 0.0;   // max |F| (and |T|/R) over the mean contact force
  double tolerance = 0.0;  // the residual it relaxes to
  /// The first (steps 0) or the converged report of a relaxation: worth showing even when a
  /// display throttles the others.
  bool milestone() const { return steps == 0 || residual <= tolerance; }
};

struct DemModuliOptions {
  double kn = 1.0;
  double kt = 0.0;
  bool prestress = false;
  double eps0 = 1e-4;
  double force_tolerance = 1e-9;  // max |F| (and |T|/R) over the mean contact force
  std::int64_t max_steps = 2'000'000;
  Relaxation relaxation = Relaxation::fire;
  // Damped: drag rate g_b in units of sqrt(kn / m), m the mean disk mass (force -m g_b v).
  double damping = 0.05;
  bool voigt = false;                                      // also the xy path, for the full C
  std::function<void(const DemModuliProgress&)> progress;  // optional; does not change results
  // Polled at every residual check: true ends the measurement with ComputeError "stopped".
  std::function<bool()> stop;
};

struct DemModuliResult {
  double K = 0.0, G = 0.0;
  Voigt voigt{};                              // columns xx, yy, xy when requested (else zero)
  core::Mat2 stress_isotropic, stress_shear;  // stress increments of the two paths
  std::int64_t steps = 0;                     // FIRE or velocity-Verlet steps, all paths
  double residual = 0.0;                      // worst final max |F| / mean contact force
  bool converged = false;                     // every path reached the tolerance
  double seconds = 0.0;
  // The per-contact field (per unit strain), as ModuliResult holds it for the exact route.
  packing::RattlerMask mask;            // rattler rule: 2 contacts if kt > 0, else 3
  packing::ContactNetwork network;      // load-bearing contacts of the prepared packing
  std::vector<double> prestress_force;  // f0 per load-bearing contact (empty without)
  double prestress_imbalance = 0.0;     // as ModuliResult's
  LoadResponse isotropic;               // E = diag(1, 1); stress = stress_isotropic
  LoadResponse shear;                   // E = diag(1, -1); stress = stress_shear
};

/// Throws InputError on invalid options and ComputeError when a relaxation does not converge or
/// `stop` asks it to end.
DemModuliResult dem_moduli(const packing::Packing& packing, const DemModuliOptions& options);

}  // namespace granmod::elasticity
