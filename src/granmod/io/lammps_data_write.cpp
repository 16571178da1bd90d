// Writer of LAMMPS data files (atom_style sphere, 2D); see lammps_data.hpp.
#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"
#include "granmod/io/coordinate_text.hpp"
#include "granmod/io/lammps_data.hpp"
#include "granmod/io/lammps_frame.hpp"

namespace granmod::io {

void write_lammps_data(const std::filesystem::path& path, const PackingData& data,
                       const LammpsWriteOptions& options) {
  const packing::Particles& p = data.packing.particles;
  const std::size_t n = p.size();
  if (data.velocities && data.velocities->size() != n) {
    throw InputError(fmt::format("cannot write '{}': {} velocities for {} particles", path.string(),
                                 data.velocities->size(), n));
  }
  const LammpsFrame frame = lammps_frame(data.packing.cell);
  std::string title = options.title;
  std::replace(title.begin(), title.end(), '\n', ' ');
  write_atomically(path, [&](std::ostream& os) {
    fmt::memory_buffer b;
    auto out = std::back_inserter(b);
    fmt::format_to(out,
                   "{}; 2D disks: density column = rho2*3/(4r), so that LAMMPS mass "
                   "density*(4/3)*pi*r^3 = rho2*pi*r^2\n\n",
                   title);
    fmt::format_to(out, "{} atoms\n1 atom types\n\n", n);
    fmt::format_to(out, "0 {} xlo xhi\n0 {} ylo yhi\n-0.5 0.5 zlo zhi\n", frame.lx, frame.ly);
    const bool tilted = options.always_triclinic || frame.xy != 0.0 ||
                        data.packing.cell.h().xy != 0.0 || data.packing.cell.h().yx != 0.0;
    if (tilted) fmt::format_to(out, "{} 0 0 xy xz yz\n", frame.xy);
    fmt::format_to(out, "\nAtoms # sphere\n\n");
    for (std::size_t i = 0; i < n; ++i) {
      const WrappedPosition w = wrap_for_lammps(frame, p.position(i));
      // LAMMPS keeps image flags in 10 bits per direction by default (-512 .. 511).
      if (std::abs(w.ix) > 511 || std::abs(w.iy) > 511) {
        throw InputError(fmt::format(
            "cannot write '{}': particle id {} lies {} cell lengths from the box, beyond the "
            "range of LAMMPS image flags (wrap the positions first)",
            path.string(), p.id[i], std::max(std::abs(w.ix), std::abs(w.iy))));
      }
      const double density = p.density[i] * 3.0 / (4.0 * p.radius[i]);
      std::string cx = fmt::format("{}", w.x.x), cy = fmt::format("{}", w.x.y);
      if (p.has_low_parts() && !frame.rotated) {
        // hi + lo less the image shift (the one the reader adds back), exactly
        const core::Vec2 image =
            frame.cell.to_cartesian({static_cast<double>(w.ix), static_cast<double>(w.iy)});
        const core::TwoSum wx = core::compensated_add(p.x[i], p.x_low[i], -image.x);
        const core::TwoSum wy = core::compensated_add(p.y[i], p.y_low[i], -image.y);
        cx = format_coordinate(wx.sum, wx.error);
        cy = format_coordinate(wy.sum, wy.error);
      }
      fmt::format_to(out, "{} 1 {} {} {} {} 0 {} {} 0\n", p.id[i], 2.0 * p.radius[i], density, cx,
                     cy, w.ix, w.iy);
    }
    if (data.velocities) {
      const Velocities& v = *data.velocities;
      fmt::format_to(out, "\nVelocities\n\n");
      for (std::size_t i = 0; i < n; ++i) {
        const core::Vec2 vi = frame.rotation * core::Vec2{v.vx[i], v.vy[i]};
        fmt::format_to(out, "{} {} {} 0 0 0 {}\n", p.id[i], vi.x, vi.y, v.omega[i]);
      }
    }
    os.write(b.data(), static_cast<std::streamsize>(b.size()));
  });
}

}  // namespace granmod::io
