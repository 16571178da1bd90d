#pragma once
// LAMMPS data files, `atom_style sphere`, 2D (DESIGN.md section 3, ecosystem.md section 2):
// header `N atoms`, `xlo xhi`, `ylo yhi`, `zlo zhi` (must contain 0), optional `xy xz yz`
// (xz = yz = 0); section `Atoms # sphere` with columns id type diameter density x y z [ix iy iz]
// (every z = 0) and optional `Velocities` (id vx vy vz wx wy wz).
//
// Mass convention: LAMMPS sets m = density (4/3) pi r^3 even in 2D, so a disk of area density
// rho2 (m = rho2 pi r^2) is stored as density = rho2 3 / (4 r); the reader inverts it,
// rho2 = density 4 r / 3. Positions are unwrapped with the image flags (x + ix a + iy b), ids
// are kept and the particles are returned sorted by id. Atom types are not kept; the box origin
// (xlo, ylo) is not kept either (positions stay as in the file, which is the same periodic
// packing).
#include <filesystem>
#include <string>
#include <string_view>

#include "granmod/io/packing_data.hpp"

namespace granmod::io {

/// Parses the text of a data file; `name` prefixes error messages ("<name>:<line>: ...").
PackingData parse_lammps_data(std::string_view text, const std::string& name);
PackingData read_lammps_data(const std::filesystem::path& path);

struct LammpsWriteOptions {
  std::string title = "granmod packing";  // first line; the mass convention is appended
  bool always_triclinic = false;          // write `xy xz yz` even for a rectangular cell
};

/// Writes atomically. A cell not of the LAMMPS form is rotated (positions and velocities with
/// it) and its tilt reduced to |xy| <= lx/2; atoms are wrapped into the box with image flags.
void write_lammps_data(const std::filesystem::path& path, const PackingData& data,
                       const LammpsWriteOptions& options = {});

}  // namespace granmod::io
