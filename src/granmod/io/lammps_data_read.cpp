// Reader of LAMMPS data files (atom_style sphere, 2D); see lammps_data.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/coordinate_text.hpp"
#include "granmod/io/lammps_data.hpp"
#include "granmod/io/text_reader.hpp"

namespace granmod::io {

namespace {

constexpr std::array<std::string_view, 4> kIgnoredSections = {"Masses", "Pair Coeffs",
                                                              "PairIJ Coeffs", "Atom Type Labels"};
constexpr std::array<std::string_view, 16> kUnsupportedSections = {"Bonds",
                                                                   "Angles",
                                                                   "Dihedrals",
                                                                   "Impropers",
                                                                   "Ellipsoids",
                                                                   "Lines",
                                                                   "Triangles",
                                                                   "Bodies",
                                                                   "Bond Coeffs",
                                                                   "Angle Coeffs",
                                                                   "Dihedral Coeffs",
                                                                   "Improper Coeffs",
                                                                   "BondBond Coeffs",
                                                                   "BondAngle Coeffs",
                                                                   "MiddleBondTorsion Coeffs",
                                                                   "EndBondTorsion Coeffs"};

bool is_section(std::string_view s) {
  if (s == "Atoms" || s == "Velocities") return true;
  return std::find(kIgnoredSections.begin(), kIgnoredSections.end(), s) != kIgnoredSections.end() ||
         std::find(kUnsupportedSections.begin(), kUnsupportedSections.end(), s) !=
             kUnsupportedSections.end();
}

bool is_topology_count(std::string_view w) {
  return w == "bonds" || w == "angles" || w == "dihedrals" || w == "impropers" ||
         w == "ellipsoids" || w == "lines" || w == "triangles" || w == "bodies";
}

struct Header {
  std::optional<std::int64_t> atoms;
  std::int64_t atom_types = 1;
  std::optional<std::array<double, 2>> x, y, z;
  std::array<double, 3> tilt = {0.0, 0.0, 0.0};
  std::size_t x_line = 0, z_line = 0, tilt_line = 0;
};

struct AtomRows {
  std::vector<std::int64_t> id;
  std::vector<double> diameter, density, x, y;
  std::vector<double> x_low, y_low;  // low parts of centres written with more digits
  std::vector<std::array<std::int64_t, 2>> image;
  std::vector<std::size_t> line;
};

double field_double(const TextReader& r, std::string_view section, std::string_view what,
                    std::string_view text) {
  const auto v = parse_double(text);
  if (!v) r.fail(fmt::format("{}: {} '{}' is not a number", section, what, excerpt(text)));
  return *v;
}

std::int64_t field_int(const TextReader& r, std::string_view section, std::string_view what,
                       std::string_view text) {
  const auto v = parse_int(text);
  if (!v) r.fail(fmt::format("{}: {} '{}' is not an integer", section, what, excerpt(text)));
  return *v;
}

// One header line (already stripped of its comment, non-empty, not a section keyword).
void parse_header_line(const TextReader& r, std::string_view s, Header& h) {
  const auto f = split_fields(s);
  const auto ends_with = [&](std::initializer_list<std::string_view> words) {
    if (f.size() < words.size()) return false;
    std::size_t k = f.size() - words.size();
    for (std::string_view w : words) {
      if (f[k++] != w) return false;
    }
    return true;
  };
  const auto count = [&](std::string_view what) {
    const auto v = parse_int(f[0]);
    if (!v || *v < 0) {
      r.fail(fmt::format("header: {} '{}' is not a non-negative integer", what, excerpt(f[0])));
    }
    return *v;
  };
  const auto range = [&](std::string_view what) {
    const double lo = field_double(r, "header", what, f[0]);
    const double hi = field_double(r, "header", what, f[1]);
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
      r.fail(fmt::format("header: {} range '{} {}' is not an interval with lo < hi", what, f[0],
                         f[1]));
    }
    return std::array<double, 2>{lo, hi};
  };
  if (f.size() == 2 && f[1] == "atoms") {
    h.atoms = count("atom count");
  } else if (f.size() == 3 && ends_with({"atom", "types"})) {
    h.atom_types = count("atom type count");
  } else if (f.size() == 4 && ends_with({"xlo", "xhi"})) {
    h.x = range("xlo xhi");
    h.x_line = r.line_number();
  } else if (f.size() == 4 && ends_with({"ylo", "yhi"})) {
    h.y = range("ylo yhi");
  } else if (f.size() == 4 && ends_with({"zlo", "zhi"})) {
    h.z = range("zlo zhi");
    h.z_line = r.line_number();
  } else if (f.size() == 6 && ends_with({"xy", "xz", "yz"})) {
    for (std::size_t k = 0; k < 3; ++k) {
      h.tilt[k] = field_double(r, "header", "tilt", f[k]);
      if (!std::isfinite(h.tilt[k]))
        r.fail(fmt::format("header: tilt '{}' is not finite", excerpt(f[k])));
    }
    if (h.tilt[1] != 0.0 || h.tilt[2] != 0.0) {
      r.fail("header: xz and yz tilts must be 0 for a 2D packing");
    }
    h.tilt_line = r.line_number();
  } else if (f.size() == 2 && is_topology_count(f[1])) {
    if (count(f[1]) != 0) {
      r.fail(fmt::format("header: '{}' is not supported by atom_style sphere", excerpt(s)));
    }
  } else if ((f.size() == 3 && f[2] == "types") || ends_with({"per", "atom"})) {
    // bond/angle/... types and "extra ... per atom" reservations: harmless without topology.
  } else {
    r.fail(fmt::format("header: unrecognised line '{}'", excerpt(s)));
  }
}

// Reads `n` data rows of the current section; calls row(fields) for each. Blank lines before
// and between rows are skipped; a row count short of n means a truncated file.
template <class Row>
void read_rows(TextReader& r, std::string_view section, std::int64_t n, Row&& row) {
  std::int64_t found = 0;
  while (found < n) {
    if (!r.next()) {
      r.fail(fmt::format("{}: file ends after {} of {} declared atoms (truncated file?)", section,
                         found, n));
    }
    const std::string_view s = strip_comment(r.line());
    if (s.empty()) continue;
    if (is_section(s)) {
      r.fail(fmt::format("{}: section '{}' starts after {} of {} declared atoms", section, s, found,
                         n));
    }
    row(split_fields(s));
    ++found;
  }
}

void read_atom_row(const TextReader& r, const std::vector<std::string_view>& f, AtomRows& a,
                   std::int64_t atom_types) {
  if (f.size() != 7 && f.size() != 10) {
    r.fail(
        fmt::format("Atoms: expected 7 or 10 columns (id type diameter density x y z [ix iy "
                    "iz]), found {}",
                    f.size()));
  }
  const std::int64_t id = field_int(r, "Atoms", "atom id", f[0]);
  if (id <= 0) r.fail(fmt::format("Atoms: atom id {} is not positive", id));
  const std::int64_t type = field_int(r, "Atoms", "atom type", f[1]);
  if (type < 1 || type > atom_types) {
    r.fail(fmt::format("Atoms: atom type {} is outside 1..{} (atom id {})", type, atom_types, id));
  }
  const double d = field_double(r, "Atoms", "diameter", f[2]);
  if (!std::isnormal(d) || !(d > 0.0)) {
    r.fail(fmt::format("Atoms: diameter '{}' is not a positive finite number (atom id {})",
                       excerpt(f[2]), id));
  }
  const double rho = field_double(r, "Atoms", "density", f[3]);
  if (!std::isfinite(rho) || !(rho > 0.0)) {
    r.fail(fmt::format("Atoms: density '{}' is not a positive finite number (atom id {})",
                       excerpt(f[3]), id));
  }
  std::array<double, 3> x{};
  for (std::size_t k = 0; k < 3; ++k) {
    x[k] = field_double(r, "Atoms", "coordinate", f[4 + k]);
    if (!std::isfinite(x[k])) {
      r.fail(
          fmt::format("Atoms: coordinate '{}' is not finite (atom id {})", excerpt(f[4 + k]), id));
    }
  }
  if (x[2] != 0.0) {
    r.fail(
        fmt::format("Atoms: z = {} but a 2D packing needs z = 0 (atom id {})", excerpt(f[6]), id));
  }
  std::array<std::int64_t, 2> image{0, 0};
  if (f.size() == 10) {
    image[0] = field_int(r, "Atoms", "image flag", f[7]);
    image[1] = field_int(r, "Atoms", "image flag", f[8]);
    (void)field_int(r, "Atoms", "image flag", f[9]);
  }
  a.id.push_back(id);
  a.diameter.push_back(d);
  a.density.push_back(rho);
  a.x.push_back(x[0]);
  a.y.push_back(x[1]);
  const auto cx = parse_coordinate(f[4]), cy = parse_coordinate(f[5]);
  const bool low = cx && cy && (cx->error != 0.0 || cy->error != 0.0);
  if (low && a.x_low.empty()) {
    a.x_low.assign(a.x.size() - 1, 0.0);
    a.y_low.assign(a.y.size() - 1, 0.0);
  }
  if (!a.x_low.empty()) {
    a.x.back() = low ? cx->sum : x[0];
    a.y.back() = low ? cy->sum : x[1];
    a.x_low.push_back(low ? cx->error : 0.0);
    a.y_low.push_back(low ? cy->error : 0.0);
  }
  a.image.push_back(image);
  a.line.push_back(r.line_number());
}

}  // namespace

PackingData parse_lammps_data(std::string_view text, const std::string& name) {
  if (trim(text).empty()) throw InputError(fmt::format("{}: file is empty", name));
  TextReader r(name, text);
  r.next();  // the title line
  Header h;
  std::string_view section;
  while (r.next()) {
    std::string_view comment;
    const std::string_view s = strip_comment(r.line(), &comment);
    if (s.empty()) continue;
    if (is_section(s)) {
      section = s;
      break;
    }
    parse_header_line(r, s, h);
  }
  if (!h.atoms) r.fail("header: missing 'N atoms' line");
  if (!h.x || !h.y || !h.z) r.fail("header: missing 'xlo xhi', 'ylo yhi' or 'zlo zhi' line");
  if (!((*h.z)[0] < 0.0 && (*h.z)[1] > 0.0)) {
    throw InputError(
        fmt::format("{}:{}: header: zlo zhi ({} {}) must contain z = 0 for a 2D packing", name,
                    h.z_line, (*h.z)[0], (*h.z)[1]));
  }
  const std::int64_t natoms = *h.atoms;

  AtomRows atoms;
  std::unordered_map<std::int64_t, std::size_t> index_of;  // id -> row
  bool have_atoms = false;
  std::optional<Velocities> vel;
  while (!section.empty()) {
    const std::string_view current = section;
    section = {};
    if (current == "Atoms") {
      std::string_view style;
      strip_comment(r.line(), &style);
      if (!style.empty() && style != "sphere") {
        r.fail(
            fmt::format("Atoms: atom_style '{}' is not supported (need sphere)", excerpt(style)));
      }
      if (have_atoms) r.fail("Atoms: second Atoms section");
      have_atoms = true;
      read_rows(r, "Atoms", natoms, [&](const std::vector<std::string_view>& f) {
        read_atom_row(r, f, atoms, h.atom_types);
        const auto [it, fresh] = index_of.emplace(atoms.id.back(), atoms.id.size() - 1);
        if (!fresh) {
          r.fail(fmt::format("Atoms: duplicate atom id {} (first on line {})", atoms.id.back(),
                             atoms.line[it->second]));
        }
      });
    } else if (current == "Velocities") {
      if (!have_atoms) r.fail("Velocities: section comes before Atoms");
      vel.emplace();
      vel->resize(static_cast<std::size_t>(natoms));
      std::vector<std::uint8_t> seen(static_cast<std::size_t>(natoms), 0);
      read_rows(r, "Velocities", natoms, [&](const std::vector<std::string_view>& f) {
        if (f.size() != 7) {
          r.fail(fmt::format("Velocities: expected 7 columns (id vx vy vz wx wy wz), found {}",
                             f.size()));
        }
        const std::int64_t id = field_int(r, "Velocities", "atom id", f[0]);
        const auto it = index_of.find(id);
        if (it == index_of.end()) r.fail(fmt::format("Velocities: atom id {} is not in Atoms", id));
        if (seen[it->second]++) r.fail(fmt::format("Velocities: duplicate atom id {}", id));
        std::array<double, 6> v{};
        for (std::size_t k = 0; k < 6; ++k) {
          v[k] = field_double(r, "Velocities", "velocity", f[1 + k]);
          if (!std::isfinite(v[k])) {
            r.fail(fmt::format("Velocities: value '{}' is not finite (atom id {})",
                               excerpt(f[1 + k]), id));
          }
        }
        vel->vx[it->second] = v[0];
        vel->vy[it->second] = v[1];
        vel->omega[it->second] = v[5];
      });
    } else if (std::find(kUnsupportedSections.begin(), kUnsupportedSections.end(), current) !=
               kUnsupportedSections.end()) {
      r.fail(fmt::format("section '{}' is not supported by atom_style sphere", current));
    }
    // Between sections (and for ignored sections, their rows) until the next keyword.
    const bool ignored = current != "Atoms" && current != "Velocities";
    while (r.next()) {
      const std::string_view s = strip_comment(r.line());
      if (s.empty()) continue;
      if (is_section(s)) {
        section = s;
        break;
      }
      if (!ignored) {
        r.fail(
            fmt::format("{}: more rows than the {} atoms declared in the header", current, natoms));
      }
    }
  }
  if (!have_atoms) {
    if (natoms == 0) throw InputError(fmt::format("{}: packing has no atoms", name));
    throw InputError(fmt::format("{}: no Atoms section (truncated file?)", name));
  }

  // Cell and unwrapped positions.
  const double lx = (*h.x)[1] - (*h.x)[0], ly = (*h.y)[1] - (*h.y)[0], xy = h.tilt[0];
  PackingData out;
  try {
    out.packing.cell = core::Cell::triclinic(lx, ly, xy);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("{}:{}: header: {}", name, h.tilt_line ? h.tilt_line : h.x_line, e.what()));
  }
  const auto dmax_it = std::max_element(atoms.diameter.begin(), atoms.diameter.end());
  const double width = out.packing.cell.min_width();
  if (dmax_it != atoms.diameter.end() && !(width > *dmax_it)) {
    const std::size_t k = static_cast<std::size_t>(dmax_it - atoms.diameter.begin());
    throw InputError(fmt::format(
        "{}:{}: header: box (width {}) is not larger than the largest diameter {} (atom id {}, "
        "line {})",
        name, h.x_line, width, *dmax_it, atoms.id[k], atoms.line[k]));
  }
  const std::size_t n = atoms.id.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return atoms.id[a] < atoms.id[b]; });
  packing::Particles& p = out.packing.particles;
  p.reserve(n);
  for (std::size_t k : order) {
    const double radius = 0.5 * atoms.diameter[k];
    const auto ix = static_cast<double>(atoms.image[k][0]);
    const auto iy = static_cast<double>(atoms.image[k][1]);
    // Inverse of the writer's density = rho2 3 / (4 r): rho2 = density 4 r / 3.
    const double rho2 = atoms.density[k] * 4.0 * radius / 3.0;
    p.push_back(atoms.id[k], radius, atoms.x[k] + ix * lx + iy * xy, atoms.y[k] + iy * ly, rho2);
    if (!atoms.x_low.empty()) {
      // unwrapped by the image shift exactly, keeping the digits of the low parts
      const core::TwoSum ux = core::compensated_add(atoms.x[k], atoms.x_low[k], ix * lx + iy * xy);
      const core::TwoSum uy = core::compensated_add(atoms.y[k], atoms.y_low[k], iy * ly);
      p.add_low_parts();
      p.x.back() = ux.sum;
      p.y.back() = uy.sum;
      p.x_low.back() = ux.error;
      p.y_low.back() = uy.error;
    }
  }
  if (vel) {
    Velocities sorted;
    sorted.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      sorted.vx[i] = vel->vx[order[i]];
      sorted.vy[i] = vel->vy[order[i]];
      sorted.omega[i] = vel->omega[order[i]];
    }
    out.velocities = std::move(sorted);
  }
  packing::validate(out.packing, name.c_str());
  return out;
}

PackingData read_lammps_data(const std::filesystem::path& path) {
  return parse_lammps_data(read_text_file(path), path.string());
}

}  // namespace granmod::io
