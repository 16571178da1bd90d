#pragma once
// What every prediction returns (DESIGN.md section 3, `theory`): the Voigt stiffness, K, G and
// G_avg, and the relative displacement it predicts at every load-bearing contact under the
// isotropic load E = diag(1, 1) and the shear load E = diag(1, -1), so that the fluctuation
// analysis runs on it exactly as on the exact solution.
#include <cstddef>
#include <string>
#include <vector>

#include "granmod/elasticity/voigt.hpp"
#include "granmod/packing/stress.hpp"

namespace granmod::theory {

/// The predicted response at every contact to one applied strain (unit amplitude).
struct PredictedResponse {
  std::vector<double> dn, dt;                         // total relative displacement
  std::vector<double> fluct_n, fluct_t_u, fluct_t_w;  // d~_n, (v^q - v^p).t, -(R^q w^q + R^p w^p)
  std::vector<double> fx, fy;                         // force on p from q
  packing::StressSum stress;
};

struct TheoryResult {
  std::string method;  // uniform, 1pf, pf, shell_M, pair_shell_M
  elasticity::Voigt voigt{};
  double K = 0.0, G = 0.0, G_avg = 0.0;
  PredictedResponse isotropic;       // E = diag(1, 1)
  PredictedResponse shear;           // E = diag(1, -1)
  std::size_t local_systems = 0;     // subassemblies solved
  std::size_t singular_systems = 0;  // of which singular (pseudo-inverse rule)
  double mean_members = 0.0;         // mean subassembly size (particles)
  // Subassemblies that hold the whole load-bearing network (the shells reach every particle):
  // solved once, the exact response. All of local_systems: the method gives the exact moduli.
  std::size_t whole_network_systems = 0;
  double seconds = 0.0;
};

/// The paper's isotropic uniform-strain formulas: K/kn = n_S Gamma mean(l^2) / 8 and
/// G/kn = n_S Gamma (1 + kt/kn) mean(l^2) / 16, with n_S Gamma = 2 Nc / S.
struct IsotropicUniformStrain {
  double K = 0.0, G = 0.0;
};

}  // namespace granmod::theory
