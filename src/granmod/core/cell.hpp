#pragma once
// The periodic cell: a parallelogram with matrix h whose columns are the cell vectors a and b
// (DESIGN.md section 2). Area S = det h > 0. An affine strain E maps h -> (I + E) h.
//
// Minimum image in strongly tilted cells: the lattice {h n} is described internally by a
// Lagrange-Gauss reduced basis R = h M (M integer, unimodular). In a reduced basis the closest
// lattice vector to any point lies among the 3x3 neighbours of the rounded fractional
// coordinates, so the minimum image is exact for any tilt.
#include <array>

#include "granmod/core/mat2.hpp"

namespace granmod::core {

/// Integer image shift in units of the cell vectors: the image of x is x + h (na, nb).
struct ImageShift {
  int na = 0;
  int nb = 0;
  friend constexpr bool operator==(ImageShift, ImageShift) = default;
};

/// A displacement reduced to its minimum image, with the shift that produced it.
struct MinimumImage {
  Vec2 d;
  ImageShift shift;
};

class Cell {
 public:
  /// Throws InputError unless h is finite with det h > 0.
  explicit Cell(const Mat2& h);
  static Cell rectangle(double lx, double ly);
  /// LAMMPS triclinic convention: a = (lx, 0), b = (xy, ly).
  static Cell triclinic(double lx, double ly, double xy);

  const Mat2& h() const { return h_; }
  const Mat2& h_inverse() const { return h_inv_; }
  double area() const { return h_.det(); }

  Vec2 to_fractional(Vec2 x) const { return h_inv_ * x; }
  Vec2 to_cartesian(Vec2 s) const { return h_ * s; }
  Vec2 shift_vector(ImageShift n) const { return h_ * Vec2{double(n.na), double(n.nb)}; }

  /// Maps x into the parallelogram h [0,1)^2.
  Vec2 wrap(Vec2 x) const;
  /// Shortest periodic image of a displacement d (exact for any tilt).
  MinimumImage minimum_image(Vec2 d) const;
  /// Minimum image by rounding in the reduced basis only. Exact when |true image| is below half
  /// of min_width(); the fast path used by neighbour searches that assert that bound.
  MinimumImage minimum_image_fast(Vec2 d) const;

  /// Perpendicular widths of the reduced cell (distance between opposite sides).
  std::array<double, 2> reduced_widths() const;
  /// The smallest perpendicular width of the lattice's reduced cell.
  double min_width() const;
  /// Reduced basis R = h M; columns are the reduced cell vectors.
  const Mat2& reduced() const { return reduced_; }
  const Mat2& reduced_inverse() const { return reduced_inv_; }
  /// Convert an integer shift in the reduced basis to the h basis.
  ImageShift reduced_to_h(int ma, int mb) const {
    return {m_[0][0] * ma + m_[0][1] * mb, m_[1][0] * ma + m_[1][1] * mb};
  }

  /// The cell after the affine strain E: h -> (I + E) h.
  Cell deformed(const Mat2& strain) const;
  friend bool operator==(const Cell& a, const Cell& b) { return a.h_ == b.h_; }

 private:
  Mat2 h_;
  Mat2 h_inv_;
  Mat2 reduced_;
  Mat2 reduced_inv_;
  std::array<std::array<int, 2>, 2> m_{};  // reduced = h * m_
};

}  // namespace granmod::core
