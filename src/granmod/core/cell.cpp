#include "granmod/core/cell.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "granmod/core/error.hpp"

namespace granmod::core {

namespace {

bool finite(const Mat2& m) {
  return std::isfinite(m.xx) && std::isfinite(m.xy) && std::isfinite(m.yx) && std::isfinite(m.yy);
}

}  // namespace

Cell::Cell(const Mat2& h) : h_(h) {
  if (!finite(h)) throw InputError("cell matrix is not finite");
  const double det = h.det();
  const double scale = norm2(h.col0()) + norm2(h.col1());
  if (!(det > 1e-14 * scale)) {
    throw InputError(
        "cell matrix has non-positive or vanishing area (det h = " + std::to_string(det) + ")");
  }
  h_inv_ = h.inverse();

  // Lagrange-Gauss reduction of the basis (a, b), tracking the integer transform.
  Vec2 a = h.col0(), b = h.col1();
  std::array<std::array<int, 2>, 2> m = {{{1, 0}, {0, 1}}};  // columns: a = h m[.][0]
  for (int iter = 0; iter < 10000; ++iter) {
    if (norm2(b) < norm2(a)) {
      std::swap(a, b);
      std::swap(m[0][0], m[0][1]);
      std::swap(m[1][0], m[1][1]);
    }
    const double mu = std::nearbyint(dot(a, b) / norm2(a));
    if (mu == 0.0) break;
    // The integer transform must stay inside int (a cell that needs more is degenerate).
    constexpr double kMaxStep = 1e9;
    const double m01 = m[0][1] - mu * m[0][0], m11 = m[1][1] - mu * m[1][0];
    if (!(std::abs(mu) <= kMaxStep && std::abs(m01) <= kMaxStep && std::abs(m11) <= kMaxStep)) {
      throw InputError("cell matrix is too elongated to reduce (more than 1e9 cell vectors)");
    }
    b -= mu * a;
    m[0][1] = static_cast<int>(m01);
    m[1][1] = static_cast<int>(m11);
  }
  if (cross(a, b) < 0.0) {  // keep a right-handed reduced basis
    b = -b;
    m[0][1] = -m[0][1];
    m[1][1] = -m[1][1];
  }
  reduced_ = Mat2::from_columns(a, b);
  reduced_inv_ = reduced_.inverse();
  m_ = m;
}

Cell Cell::rectangle(double lx, double ly) {
  return Cell(Mat2::diag(lx, ly));
}

Cell Cell::triclinic(double lx, double ly, double xy) {
  return Cell(Mat2{lx, xy, 0.0, ly});
}

Vec2 Cell::wrap(Vec2 x) const {
  Vec2 s = to_fractional(x);
  s.x -= std::floor(s.x);
  s.y -= std::floor(s.y);
  if (s.x >= 1.0) s.x = 0.0;  // guards the rounding of tiny negative values
  if (s.y >= 1.0) s.y = 0.0;
  return to_cartesian(s);
}

MinimumImage Cell::minimum_image_fast(Vec2 d) const {
  const Vec2 s = reduced_inv_ * d;
  const double ra = -std::nearbyint(s.x), rb = -std::nearbyint(s.y);
  const Vec2 image = d + reduced_ * Vec2{ra, rb};
  return {image, reduced_to_h(static_cast<int>(ra), static_cast<int>(rb))};
}

MinimumImage Cell::minimum_image(Vec2 d) const {
  const Vec2 s = reduced_inv_ * d;
  const double ra = -std::nearbyint(s.x), rb = -std::nearbyint(s.y);
  const Vec2 base = d + reduced_ * Vec2{ra, rb};
  double best = std::numeric_limits<double>::infinity();
  int best_a = 0, best_b = 0;
  Vec2 best_d = base;
  for (int ia = -1; ia <= 1; ++ia) {
    for (int ib = -1; ib <= 1; ++ib) {
      const Vec2 c = base + reduced_ * Vec2{double(ia), double(ib)};
      const double n2 = norm2(c);
      if (n2 < best) {
        best = n2;
        best_a = ia;
        best_b = ib;
        best_d = c;
      }
    }
  }
  return {best_d, reduced_to_h(static_cast<int>(ra) + best_a, static_cast<int>(rb) + best_b)};
}

std::array<double, 2> Cell::reduced_widths() const {
  const double s = area();
  return {s / norm(reduced_.col1()), s / norm(reduced_.col0())};
}

double Cell::min_width() const {
  const auto w = reduced_widths();
  return std::min(w[0], w[1]);
}

Cell Cell::deformed(const Mat2& strain) const {
  return Cell((Mat2::identity() + strain) * h_);
}

}  // namespace granmod::core
