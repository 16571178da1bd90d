#pragma once
// JSON pieces shared by the `moduli` and `theory` results (DESIGN.md section 3): the Voigt
// stiffness, the fluctuation coefficients and their identity checks.
#include "granmod/analysis/distributions.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/elasticity/voigt.hpp"
#include "granmod/io/json_output.hpp"

namespace granmod::io {

/// [[C11, C12, C13], [C21, C22, C23], [C31, C32, C33]] (xx, yy, xy; engineering shear).
Json voigt_json(const elasticity::Voigt& c);

/// `beta_n`, `alpha_n`, `alpha_t`, `alpha_t_u`, `alpha_t_omega` (per-contact slopes), and the
/// same keys under `group_average` with `bins`.
Json fluctuations_json(const analysis::FluctuationCoefficients& f);

/// The distributions of d~ / affine part: `isotropic_n`, `shear_n`, `shear_t`, each with
/// `edges`, `density`, `counted`, `outside`, `mean`.
Json histograms_json(const analysis::FluctuationHistograms& h);

/// The identity checks of analysis::check_identities.
Json identities_json(const analysis::IdentityCheck& check);

}  // namespace granmod::io
