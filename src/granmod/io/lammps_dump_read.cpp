// Reader of LAMMPS `dump custom` frames; see lammps_dump_read.hpp.
#include "granmod/io/lammps_dump_read.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/text_reader.hpp"

namespace granmod::io {

namespace {

constexpr std::string_view kItem = "ITEM:";

struct Box {
  double xlo = 0.0, ylo = 0.0, lx = 1.0, ly = 1.0, xy = 0.0;
  std::size_t line = 0;  // the BOX BOUNDS item's line
};

// Where the wanted columns are (indices into a row).
struct Columns {
  std::size_t count = 0;
  std::optional<std::size_t> id, radius, diameter, x, y, ix, iy, mass, vx, vy, omega;
  bool scaled = false;   // xs ys / xsu ysu
  bool wrapped = false;  // x y / xs ys: unwrapped with ix iy when present
};

struct Rows {
  std::vector<std::int64_t> id;
  std::vector<double> radius, x, y, density, vx, vy, omega;
};

}  // namespace

bool DumpReader::read_line() {
  if (!std::getline(in_, line_)) return false;
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  ++number_;
  return true;
}

void DumpReader::fail(std::string_view item, std::string_view message) const {
  throw InputError(fmt::format("{}:{}: {}: {}", name_, number_, item, message));
}

std::optional<DumpFrame> DumpReader::next() {
  return frame(true);
}

bool DumpReader::skip() {
  return frame(false).has_value();
}

std::optional<DumpFrame> DumpReader::frame(bool keep) {
  do {
    if (!read_line()) return std::nullopt;
  } while (trim(line_).empty());

  // The value line of a one-value item.
  const auto value = [&](std::string_view item, std::string_view what) {
    if (!read_line()) fail(item, "file ends before its value (truncated file?)");
    const auto v = parse_int(trim(line_));
    if (!v || *v < 0) {
      fail(item, fmt::format("{} '{}' is not a non-negative integer", what, excerpt(trim(line_))));
    }
    return *v;
  };
  const auto number = [&](std::string_view text) {
    const auto v = parse_double(text);
    if (!v || !std::isfinite(*v)) {
      fail("BOX BOUNDS", fmt::format("'{}' is not a finite number", excerpt(text)));
    }
    return *v;
  };

  std::optional<std::int64_t> step, natoms;
  std::optional<Box> box;
  std::string header;
  for (;;) {
    const std::string_view s = trim(line_);
    if (!s.starts_with(kItem)) {
      fail("dump", fmt::format("expected an ITEM: line, found '{}'{}", excerpt(s),
                               frames_ > 0 ? " (more rows than the atoms declared?)" : ""));
    }
    const std::string_view item = trim(s.substr(kItem.size()));
    if (item == "TIMESTEP") {
      if (step) fail("TIMESTEP", "second TIMESTEP before the frame's ATOMS (truncated frame?)");
      step = value("TIMESTEP", "step");
    } else if (item == "NUMBER OF ATOMS") {
      natoms = value("NUMBER OF ATOMS", "atom count");
    } else if (item == "TIME" || item == "UNITS") {
      if (!read_line()) fail(item, "file ends before its value (truncated file?)");
    } else if (item.starts_with("BOX BOUNDS")) {
      const auto f = split_fields(item.substr(10));
      const bool tilted = f.size() >= 3 && f[0] == "xy" && f[1] == "xz" && f[2] == "yz";
      const std::size_t flags = f.size() - (tilted ? 3 : 0);
      if (flags != 0 && flags != 3) {
        fail("BOX BOUNDS",
             fmt::format("unsupported box '{}' (need [xy xz yz] pp pp pp)", excerpt(item)));
      }
      if (flags == 3 && (f[f.size() - 3] != "pp" || f[f.size() - 2] != "pp")) {
        fail("BOX BOUNDS", fmt::format("boundaries '{} {}' are not periodic in x and y",
                                       f[f.size() - 3], f[f.size() - 2]));
      }
      Box b;
      b.line = number_;
      std::array<std::array<double, 3>, 3> v{};
      for (std::size_t k = 0; k < 3; ++k) {
        if (!read_line()) fail("BOX BOUNDS", "file ends inside the box (truncated file?)");
        const auto g = split_fields(line_);
        const std::size_t want = tilted ? 3 : 2;
        if (g.size() != want) {
          fail("BOX BOUNDS", fmt::format("expected {} numbers, found {}", want, g.size()));
        }
        for (std::size_t j = 0; j < want; ++j) v[k][j] = number(g[j]);
        if (k > 0 && v[k][2] != 0.0) fail("BOX BOUNDS", "xz and yz tilts must be 0 for 2D");
        if (k < 2 && !(v[k][1] > v[k][0])) {
          fail("BOX BOUNDS", fmt::format("'{}' is not an interval with lo < hi", excerpt(line_)));
        }
      }
      // LAMMPS writes the bounding box of a tilted cell: xlo_bound = xlo + min(0, xy), ...
      b.xy = v[0][2];
      b.xlo = v[0][0] - std::min(0.0, b.xy);
      b.lx = (v[0][1] - std::max(0.0, b.xy)) - b.xlo;
      b.ylo = v[1][0];
      b.ly = v[1][1] - v[1][0];
      if (!(b.lx > 0.0) || !std::isfinite(b.lx) || !std::isfinite(b.ly)) {
        fail("BOX BOUNDS", fmt::format("tilt {} leaves no box of positive width", b.xy));
      }
      box = b;
    } else if (item.starts_with("ATOMS")) {
      header = item.substr(5);  // the column names
      break;
    } else {
      fail("dump", fmt::format("unknown item 'ITEM: {}'", excerpt(item)));
    }
    do {
      if (!read_line()) fail("dump", "file ends before ITEM: ATOMS (truncated file?)");
    } while (trim(line_).empty());
  }

  if (!step || !natoms || !box) {
    fail("ATOMS",
         fmt::format("frame without {} before its atoms", !step     ? "ITEM: TIMESTEP"
                                                          : !natoms ? "ITEM: NUMBER OF ATOMS"
                                                                    : "ITEM: BOX BOUNDS"));
  }
  const std::size_t atoms_line = number_;
  const auto names = split_fields(header);  // views into header, not into line_
  const std::string columns = fmt::format("columns:{}", excerpt(header));
  Columns c;
  c.count = names.size();
  std::unordered_map<std::string_view, std::size_t> where;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (!where.emplace(names[k], k).second) {
      fail("ATOMS", fmt::format("column '{}' appears twice", excerpt(names[k])));
    }
  }
  const auto column = [&](std::string_view name) -> std::optional<std::size_t> {
    const auto it = where.find(name);
    return it == where.end() ? std::nullopt : std::optional(it->second);
  };
  c.id = column("id");
  c.radius = column("radius");
  c.diameter = column("diameter");
  c.mass = column("mass");
  c.vx = column("vx");
  c.vy = column("vy");
  c.omega = column("omegaz");
  c.ix = column("ix");
  c.iy = column("iy");
  constexpr std::array<std::array<std::string_view, 2>, 4> kPositions = {
      {{"xu", "yu"}, {"x", "y"}, {"xsu", "ysu"}, {"xs", "ys"}}};
  for (const auto& [px, py] : kPositions) {
    if (column(px) && column(py)) {
      c.x = column(px);
      c.y = column(py);
      c.scaled = px.starts_with("xs");
      c.wrapped = px == "x" || px == "xs";
      break;
    }
  }
  if (!c.id) fail("ATOMS", fmt::format("no 'id' column ({})", columns));
  if (!c.radius && !c.diameter) {
    fail("ATOMS", fmt::format("no 'radius' or 'diameter' column ({})", columns));
  }
  if (!c.x) {
    fail("ATOMS",
         fmt::format("no position columns, need x y, xu yu, xs ys or xsu ysu ({})", columns));
  }

  Rows rows;
  std::unordered_map<std::int64_t, std::size_t> line_of;  // id -> line
  const bool velocities = c.vx && c.vy;
  const std::int64_t n = *natoms;
  for (std::int64_t k = 0; k < n;) {
    if (!read_line()) {
      fail("ATOMS", fmt::format("file ends after {} of {} declared atoms (truncated file?)", k, n));
    }
    const std::string_view s = trim(line_);
    if (s.empty()) continue;
    if (s.starts_with(kItem)) {
      fail("ATOMS", fmt::format("frame ends after {} of {} declared atoms", k, n));
    }
    // LAMMPS ends every line; a row cut at the end of the file may still parse.
    if (in_.eof()) fail("ATOMS", "the last row has no end of line (truncated file?)");
    ++k;
    if (!keep) continue;
    const auto f = split_fields(s);
    if (f.size() != c.count) {
      fail("ATOMS", fmt::format("expected {} columns, found {}", c.count, f.size()));
    }
    const auto id = parse_int(f[*c.id]);
    if (!id || *id <= 0) {
      fail("ATOMS", fmt::format("atom id '{}' is not a positive integer", excerpt(f[*c.id])));
    }
    const auto real = [&](std::size_t at, std::string_view what, bool positive) {
      const auto v = parse_double(f[at]);
      if (!v || !std::isfinite(*v) || (positive && !(*v > 0.0))) {
        fail("ATOMS", fmt::format("{} '{}' is not a {}finite number (atom id {})", what,
                                  excerpt(f[at]), positive ? "positive " : "", *id));
      }
      return *v;
    };
    const double radius =
        c.radius ? real(*c.radius, "radius", true) : 0.5 * real(*c.diameter, "diameter", true);
    double x = real(*c.x, "coordinate", false), y = real(*c.y, "coordinate", false);
    if (c.scaled) {
      x = box->xlo + x * box->lx + y * box->xy;
      y = box->ylo + y * box->ly;
    }
    if (c.wrapped && c.ix && c.iy) {
      const auto ix = parse_int(f[*c.ix]), iy = parse_int(f[*c.iy]);
      if (!ix || !iy) fail("ATOMS", fmt::format("image flags are not integers (atom id {})", *id));
      x += static_cast<double>(*ix) * box->lx + static_cast<double>(*iy) * box->xy;
      y += static_cast<double>(*iy) * box->ly;
    }
    const auto [it, fresh] = line_of.emplace(*id, number_);
    if (!fresh) {
      fail("ATOMS", fmt::format("duplicate atom id {} (first on line {})", *id, it->second));
    }
    rows.id.push_back(*id);
    rows.radius.push_back(radius);
    rows.x.push_back(x);
    rows.y.push_back(y);
    // mass = rho pi R^2 (unit thickness)
    rows.density.push_back(
        c.mass ? real(*c.mass, "mass", true) / (std::numbers::pi * radius * radius) : 1.0);
    if (velocities) {
      rows.vx.push_back(real(*c.vx, "velocity", false));
      rows.vy.push_back(real(*c.vy, "velocity", false));
      rows.omega.push_back(c.omega ? real(*c.omega, "omegaz", false) : 0.0);
    }
  }
  ++frames_;

  DumpFrame out;
  out.step = *step;
  if (!keep) return out;
  try {
    out.data.packing.cell = core::Cell::triclinic(box->lx, box->ly, box->xy);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}:{}: BOX BOUNDS: {}", name_, box->line, e.what()));
  }
  const std::size_t count = rows.id.size();
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return rows.id[a] < rows.id[b]; });
  packing::Particles& p = out.data.packing.particles;
  p.reserve(count);
  for (std::size_t k : order)
    p.push_back(rows.id[k], rows.radius[k], rows.x[k], rows.y[k], rows.density[k]);
  if (velocities) {
    Velocities v;
    v.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      v.vx[i] = rows.vx[order[i]];
      v.vy[i] = rows.vy[order[i]];
      v.omega[i] = rows.omega[order[i]];
    }
    out.data.velocities = std::move(v);
  }
  packing::validate(out.data.packing, fmt::format("{}:{}: ATOMS", name_, atoms_line).c_str());
  return out;
}

DumpFile::DumpFile(const std::filesystem::path& path)
    : in_(open_text_file(path)), reader_(in_, path.string()) {}

bool looks_like_dump(std::string_view text) {
  return trim(text).starts_with(kItem);
}

DumpFrame read_dump_frame(const std::filesystem::path& path, std::int64_t index) {
  std::size_t total = 0;
  if (index < 0) {
    DumpFile counter(path);
    while (counter.skip()) {
    }
    total = counter.frames();
  }
  const std::int64_t wanted = index < 0 ? static_cast<std::int64_t>(total) + index : index;
  DumpFile file(path);
  std::optional<DumpFrame> frame;
  if (wanted >= 0) {
    while (file.frames() < static_cast<std::size_t>(wanted) && file.skip()) {
    }
    if (file.frames() == static_cast<std::size_t>(wanted)) frame = file.next();
  }
  if (!frame) {
    if (index >= 0) {
      while (file.skip()) {
      }
      total = file.frames();
    }
    throw InputError(
        fmt::format("{}: frame {} is out of range: the dump has {} frame{}{}", path.string(), index,
                    total, total == 1 ? "" : "s",
                    total == 0 ? "" : fmt::format(" (0 to {}, or -{} to -1)", total - 1, total)));
  }
  return std::move(*frame);
}

}  // namespace granmod::io
