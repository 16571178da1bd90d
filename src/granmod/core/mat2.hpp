#pragma once
// 2x2 matrix, row-major components: [xx xy; yx yy].
#include "granmod/core/vec2.hpp"

namespace granmod::core {

struct Mat2 {
  double xx = 0.0, xy = 0.0;
  double yx = 0.0, yy = 0.0;

  static constexpr Mat2 identity() { return {1.0, 0.0, 0.0, 1.0}; }
  static constexpr Mat2 diag(double a, double b) { return {a, 0.0, 0.0, b}; }
  /// Matrix whose columns are a and b.
  static constexpr Mat2 from_columns(Vec2 a, Vec2 b) { return {a.x, b.x, a.y, b.y}; }

  constexpr Vec2 col0() const { return {xx, yx}; }
  constexpr Vec2 col1() const { return {xy, yy}; }
  constexpr double det() const { return xx * yy - xy * yx; }
  constexpr double trace() const { return xx + yy; }
  constexpr Mat2 transpose() const { return {xx, yx, xy, yy}; }
  constexpr Mat2 inverse() const {
    const double d = det();
    return {yy / d, -xy / d, -yx / d, xx / d};
  }
  constexpr Mat2 sym() const {
    const double o = 0.5 * (xy + yx);
    return {xx, o, o, yy};
  }

  constexpr Mat2& operator+=(const Mat2& o) {
    xx += o.xx;
    xy += o.xy;
    yx += o.yx;
    yy += o.yy;
    return *this;
  }
  friend constexpr Mat2 operator+(Mat2 a, const Mat2& b) { return a += b; }
  friend constexpr Mat2 operator-(const Mat2& a, const Mat2& b) {
    return {a.xx - b.xx, a.xy - b.xy, a.yx - b.yx, a.yy - b.yy};
  }
  friend constexpr Mat2 operator*(double s, const Mat2& a) {
    return {s * a.xx, s * a.xy, s * a.yx, s * a.yy};
  }
  friend constexpr Vec2 operator*(const Mat2& m, Vec2 v) {
    return {m.xx * v.x + m.xy * v.y, m.yx * v.x + m.yy * v.y};
  }
  friend constexpr Mat2 operator*(const Mat2& a, const Mat2& b) {
    return {a.xx * b.xx + a.xy * b.yx, a.xx * b.xy + a.xy * b.yy, a.yx * b.xx + a.yy * b.yx,
            a.yx * b.xy + a.yy * b.yy};
  }
  friend constexpr bool operator==(const Mat2& a, const Mat2& b) = default;
};

/// Dyadic product a (x) b: components a_i b_j.
constexpr Mat2 outer(Vec2 a, Vec2 b) {
  return {a.x * b.x, a.x * b.y, a.y * b.x, a.y * b.y};
}

}  // namespace granmod::core
