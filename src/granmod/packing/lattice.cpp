#include "granmod/packing/lattice.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::packing {

Packing triangular_lattice(std::size_t nx, std::size_t ny, double diameter, double overlap) {
  if (nx < 3 || ny < 4 || ny % 2 != 0) {
    throw InputError(
        fmt::format("triangular lattice needs nx >= 3 and even ny >= 4, got {}x{}", nx, ny));
  }
  if (!(diameter > 0.0) || !(overlap >= 0.0) || !(overlap < diameter)) {
    throw InputError("triangular lattice needs 0 <= overlap < diameter");
  }
  const double a = diameter - overlap;  // centre spacing
  const double row = a * std::sqrt(3.0) / 2.0;
  Packing p;
  p.cell = core::Cell::rectangle(a * static_cast<double>(nx), row * static_cast<double>(ny));
  p.particles.reserve(nx * ny);
  std::int64_t id = 1;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double x = a * (static_cast<double>(i) + 0.5 * static_cast<double>(j % 2));
      p.particles.push_back(id++, diameter / 2.0, x, row * static_cast<double>(j));
    }
  }
  return p;
}

}  // namespace granmod::packing
