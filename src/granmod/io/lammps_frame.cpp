#include "granmod/io/lammps_frame.hpp"

#include <cmath>

namespace granmod::io {

LammpsFrame lammps_frame(const core::Cell& cell) {
  LammpsFrame f;
  const core::Mat2& h = cell.h();
  core::Mat2 hl = h;
  if (h.yx != 0.0) {
    // Rotate a onto the x axis: Q = [c s; -s c] with (c, s) = a / |a|.
    const double len = std::hypot(h.xx, h.yx);
    const double c = h.xx / len, s = h.yx / len;
    f.rotation = core::Mat2{c, s, -s, c};
    f.rotated = true;
    hl = f.rotation * h;
    hl.xx = len;
    hl.yx = 0.0;
  }
  f.lx = hl.xx;
  f.ly = hl.yy;
  f.xy = hl.xy;
  if (std::abs(f.xy) > 0.5 * f.lx) f.xy -= std::nearbyint(f.xy / f.lx) * f.lx;
  f.cell = core::Cell::triclinic(f.lx, f.ly, f.xy);
  return f;
}

WrappedPosition wrap_for_lammps(const LammpsFrame& frame, core::Vec2 position) {
  const core::Vec2 p = frame.rotated ? frame.rotation * position : position;
  const core::Vec2 s = frame.cell.to_fractional(p);
  WrappedPosition w;
  double na = std::floor(s.x), nb = std::floor(s.y);
  w.x = p - frame.cell.to_cartesian({na, nb});
  // Rounding can leave a coordinate just outside [0, L); move it to the neighbouring image.
  const core::Vec2 sw = frame.cell.to_fractional(w.x);
  if (sw.y >= 1.0) nb += 1.0;
  if (sw.y < 0.0) nb -= 1.0;
  w.x = p - frame.cell.to_cartesian({na, nb});
  const core::Vec2 sx = frame.cell.to_fractional(w.x);
  if (sx.x >= 1.0) na += 1.0;
  if (sx.x < 0.0) na -= 1.0;
  w.x = p - frame.cell.to_cartesian({na, nb});
  w.ix = static_cast<long>(na);
  w.iy = static_cast<long>(nb);
  return w;
}

}  // namespace granmod::io
