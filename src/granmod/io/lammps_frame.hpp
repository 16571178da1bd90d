#pragma once
// The LAMMPS form of a periodic cell: a = (lx, 0), b = (xy, ly), lx, ly > 0, |xy| <= lx / 2
// (LAMMPS refuses larger tilts without `box tilt large`). A general cell h is rotated into it
// (h = Q^T R with R upper triangular, the QR decomposition) and its tilt reduced by
// b -> b - k a, which leaves the lattice unchanged. Shared by the data and dump writers.
#include "granmod/core/cell.hpp"

namespace granmod::io {

struct LammpsFrame {
  double lx = 1.0, ly = 1.0, xy = 0.0;
  core::Mat2 rotation = core::Mat2::identity();       // maps granmod coordinates to LAMMPS ones
  bool rotated = false;                               // rotation != identity
  core::Cell cell = core::Cell::rectangle(1.0, 1.0);  // the LAMMPS-form cell
};

LammpsFrame lammps_frame(const core::Cell& cell);

/// A position in the LAMMPS frame wrapped into [0,1)^2 of the cell, with the image flags that
/// unwrap it: x_unwrapped = x + ix a + iy b.
struct WrappedPosition {
  core::Vec2 x;
  long ix = 0, iy = 0;
};

WrappedPosition wrap_for_lammps(const LammpsFrame& frame, core::Vec2 position);

}  // namespace granmod::io
