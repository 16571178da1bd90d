#pragma once
// Moduli from the 3x3 Voigt stiffness C (components xx, yy, xy; engineering shear), DESIGN.md
// section 2: K = (C11 + C22 + 2 C12)/4 from sigma11 + sigma22 = 2K (eps11 + eps22), the paper's
// pure-shear G = (C11 + C22 - 2 C12)/4 from sigma11 - sigma22 = 2G (eps11 - eps22), and the
// orientation average G_avg = (4 C33 + C11 + C22 - 2 C12)/8.
#include <array>
#include <cmath>

namespace granmod::elasticity {

using Voigt = std::array<std::array<double, 3>, 3>;

/// Uses the symmetric part of the off-diagonal pair (C12 + C21)/2.
inline double bulk_modulus(const Voigt& c) {
  return (c[0][0] + c[1][1] + c[0][1] + c[1][0]) / 4.0;
}
inline double shear_modulus(const Voigt& c) {
  return (c[0][0] + c[1][1] - c[0][1] - c[1][0]) / 4.0;
}
inline double shear_modulus_avg(const Voigt& c) {
  return (4.0 * c[2][2] + c[0][0] + c[1][1] - c[0][1] - c[1][0]) / 8.0;
}

/// Relative distance of C from the isotropic tensor with K and G_avg, in the Mandel (tensor)
/// norm: |C - C_iso| / |C_iso|. Zero for an isotropic C.
inline double anisotropy(const Voigt& c) {
  const double k = bulk_modulus(c), g = shear_modulus_avg(c);
  // Mandel components: shear rows/columns scaled by sqrt(2), C33 by 2.
  const double s2 = std::sqrt(2.0);
  const Voigt iso{{{k + g, k - g, 0.0}, {k - g, k + g, 0.0}, {0.0, 0.0, g}}};
  double num = 0.0, den = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double w = (i == 2 ? s2 : 1.0) * (j == 2 ? s2 : 1.0);
      const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
      num += std::pow(w * (c[a][b] - iso[a][b]), 2);
      den += std::pow(w * iso[a][b], 2);
    }
  }
  return den > 0.0 ? std::sqrt(num / den) : 0.0;
}

/// |C - C^T| / |C| (Frobenius): zero without prestress; with prestress the incremental Cauchy
/// stiffness need not be symmetric.
inline double voigt_asymmetry(const Voigt& c) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      num += std::pow(c[i][j] - c[j][i], 2);
      den += c[i][j] * c[i][j];
    }
  }
  return den > 0.0 ? std::sqrt(0.5 * num / den) : 0.0;
}

}  // namespace granmod::elasticity
