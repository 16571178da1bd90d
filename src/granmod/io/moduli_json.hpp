#pragma once
// The `moduli` object of a moduli result (DESIGN.md section 3), written once for
// `granmod moduli --json` and the Python module: the exact route and the DEM route.
#include "granmod/analysis/distributions.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/elasticity/dem_moduli.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/io/json_output.hpp"

namespace granmod::io {

/// "zero_modes" (count) and "zero_mode_particles" (ids) of the mechanisms of an exact response
/// (DESIGN.md section 2: information; the moduli are those of any solution).
void add_zero_modes(Json& m, const elasticity::FloppyReport& modes,
                    const std::vector<std::int64_t>& ids);

/// Exact linear response: moduli, Voigt C, coefficients `f` with their identity checks `id`,
/// histograms `h`, the packing's `info` object, residuals, solver, stage timings and eps0.
Json exact_moduli_json(const elasticity::ModuliResult& r,
                       const analysis::FluctuationCoefficients& f,
                       const analysis::IdentityCheck& id, const analysis::FluctuationHistograms& h,
                       const Json& info, double eps0, const std::vector<std::int64_t>& ids);

/// Quasi-static DEM (options `d`): the same moduli keys, coefficients and histograms of the
/// relaxed field, and the relaxation (`fire` or `damped`: steps, residual, tolerance).
Json dem_moduli_json(const elasticity::DemModuliResult& r, const elasticity::DemModuliOptions& d,
                     const analysis::FluctuationCoefficients& f,
                     const analysis::FluctuationHistograms& h, const Json& info);

}  // namespace granmod::io
