#include "granmod/io/native_format.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"
#include "granmod/io/coordinate_text.hpp"
#include "granmod/io/text_reader.hpp"

namespace granmod::io {

namespace {

constexpr std::string_view kColumns = "id radius x y rotation density";
constexpr std::string_view kColumnsVelocities = "id radius x y rotation density vx vy omega";

// Next line that is neither blank nor a comment; fails with `expected` at the end of the file.
std::string_view next_content(TextReader& r, std::string_view expected) {
  while (r.next()) {
    const std::string_view s = trim(r.line());
    if (!s.empty() && s.front() != '#') return s;
  }
  r.fail(fmt::format("file ends where {} was expected (truncated file?)", expected));
}

double number(const TextReader& r, std::string_view what, std::string_view text) {
  const auto v = parse_double(text);
  if (!v) r.fail(fmt::format("{} '{}' is not a number", what, excerpt(text)));
  return *v;
}

void check_finite(const TextReader& r, std::string_view what, std::string_view text, double v,
                  std::int64_t id) {
  if (!std::isfinite(v)) {
    r.fail(fmt::format("{} '{}' is not finite (particle id {})", what, excerpt(text), id));
  }
}

void check_positive(const TextReader& r, std::string_view what, std::string_view text, double v,
                    std::int64_t id) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    r.fail(fmt::format("{} '{}' is not a positive finite number (particle id {})", what,
                       excerpt(text), id));
  }
  if (!std::isnormal(v)) {  // no reciprocal, no time step: it fails later, obscurely
    r.fail(fmt::format("{} '{}' is subnormal (below {:.4g}; particle id {})", what, excerpt(text),
                       std::numeric_limits<double>::min(), id));
  }
}

}  // namespace

PackingData parse_native_packing(std::string_view text, const std::string& name) {
  if (trim(text).empty()) throw InputError(fmt::format("{}: file is empty", name));
  TextReader r(name, text);
  {
    const auto f = split_fields(next_content(r, "the magic line"));
    if (f.size() != 2 || f[0] != kNativeMagic) {
      r.fail(fmt::format("expected '{} {}' as the first line", kNativeMagic, kNativeVersion));
    }
    const auto version = parse_int(f[1]);
    if (!version || *version != kNativeVersion) {
      r.fail(fmt::format("unsupported format version '{}' (this build reads version {})",
                         excerpt(f[1]), kNativeVersion));
    }
  }
  PackingData out;
  std::size_t cell_line = 0;
  {
    const auto f = split_fields(next_content(r, "the 'cell' line"));
    cell_line = r.line_number();
    if (f.size() != 5 || f[0] != "cell") r.fail("expected 'cell h_xx h_xy h_yx h_yy'");
    const core::Mat2 h{number(r, "cell entry", f[1]), number(r, "cell entry", f[2]),
                       number(r, "cell entry", f[3]), number(r, "cell entry", f[4])};
    try {
      out.packing.cell = core::Cell(h);
    } catch (const InputError& e) {
      r.fail(fmt::format("cell: {}", e.what()));
    }
  }
  std::size_t n = 0;
  {
    const auto f = split_fields(next_content(r, "the 'particles' line"));
    const auto count = f.size() == 2 && f[0] == "particles" ? parse_int(f[1]) : std::nullopt;
    if (!count || *count <= 0) r.fail("expected 'particles N' with N > 0");
    n = static_cast<std::size_t>(*count);
  }
  bool with_velocities = false;
  {
    const auto f = split_fields(next_content(r, "the 'columns' line"));
    std::string joined;
    for (std::size_t k = 1; k < f.size(); ++k) {
      if (k > 1) joined.push_back(' ');
      joined.append(f[k]);
    }
    if (f.empty() || f[0] != "columns" || (joined != kColumns && joined != kColumnsVelocities)) {
      r.fail(fmt::format("expected 'columns {}' or 'columns {}'", kColumns, kColumnsVelocities));
    }
    with_velocities = joined == kColumnsVelocities;
  }
  const std::size_t ncol = with_velocities ? 9 : 6;
  // Reserved for the rows the rest of the file can hold, not for the declared count (a 500-byte
  // file declaring 2e8 particles ends with "file ends where particle row ... was expected").
  const std::size_t room = std::min(n, r.rows_that_fit(ncol));
  packing::Particles& p = out.packing.particles;
  p.reserve(room);
  if (with_velocities) out.velocities.emplace();
  std::unordered_map<std::int64_t, std::size_t> line_of;
  line_of.reserve(room);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string_view s = next_content(r, fmt::format("particle row {} of {}", i + 1, n));
    const auto f = split_fields(s);
    if (f.size() != ncol) {
      r.fail(fmt::format("particle row has {} columns, expected {}{}", f.size(), ncol,
                         s == "end" ? " (fewer rows than declared: truncated file?)" : ""));
    }
    const auto id = parse_int(f[0]);
    if (!id) r.fail(fmt::format("id '{}' is not an integer", excerpt(f[0])));
    if (*id <= 0) r.fail(fmt::format("id {} is not positive (ids start at 1)", *id));
    const auto [it, fresh] = line_of.emplace(*id, r.line_number());
    if (!fresh) r.fail(fmt::format("duplicate particle id {} (first on line {})", *id, it->second));
    double v[8];
    for (std::size_t k = 1; k < ncol; ++k) v[k - 1] = number(r, "value", f[k]);
    check_positive(r, "radius", f[1], v[0], *id);
    for (std::size_t k = 1; k < 4; ++k) check_finite(r, "coordinate", f[k + 1], v[k], *id);
    check_positive(r, "density", f[5], v[4], *id);
    p.push_back(*id, v[0], v[1], v[2], v[4]);
    p.rotation.back() = v[3];
    // centres with more digits than a double holds: their low parts
    const auto cx = parse_coordinate(f[2]), cy = parse_coordinate(f[3]);
    if (cx && cy && (cx->error != 0.0 || cy->error != 0.0)) {
      p.add_low_parts();
      p.x.back() = cx->sum;
      p.y.back() = cy->sum;
      p.x_low.back() = cx->error;
      p.y_low.back() = cy->error;
    }
    if (with_velocities) {
      for (std::size_t k = 5; k < 8; ++k) check_finite(r, "velocity", f[k + 1], v[k], *id);
      out.velocities->vx.push_back(v[5]);
      out.velocities->vy.push_back(v[6]);
      out.velocities->omega.push_back(v[7]);
    }
  }
  if (next_content(r, "'end'") != "end") r.fail("expected 'end' (more rows than declared?)");
  while (r.next()) {
    const std::string_view s = trim(r.line());
    if (!s.empty() && s.front() != '#') r.fail("unexpected content after 'end'");
  }
  const double dmax = 2.0 * packing::max_radius(p);
  if (!(out.packing.cell.min_width() > dmax)) {
    throw InputError(
        fmt::format("{}:{}: cell (width {}) is not larger than the largest diameter {}", name,
                    cell_line, out.packing.cell.min_width(), dmax));
  }
  packing::validate(out.packing, name.c_str());
  return out;
}

PackingData read_native_packing(const std::filesystem::path& path) {
  return parse_native_packing(read_text_file(path), path.string());
}

void write_native_packing(const std::filesystem::path& path, const PackingData& data,
                          const std::string& comment) {
  const packing::Particles& p = data.packing.particles;
  const std::size_t n = p.size();
  if (data.velocities && data.velocities->size() != n) {
    throw InputError(fmt::format("cannot write '{}': {} velocities for {} particles", path.string(),
                                 data.velocities->size(), n));
  }
  write_atomically(path, [&](std::ostream& os) {
    fmt::memory_buffer b;
    auto out = std::back_inserter(b);
    fmt::format_to(out, "{} {}\n", kNativeMagic, kNativeVersion);
    std::size_t start = 0;
    while (start < comment.size()) {
      std::size_t end = comment.find('\n', start);
      if (end == std::string::npos) end = comment.size();
      fmt::format_to(out, "# {}\n", std::string_view(comment).substr(start, end - start));
      start = end + 1;
    }
    const core::Mat2& h = data.packing.cell.h();
    fmt::format_to(out, "cell {} {} {} {}\nparticles {}\ncolumns {}\n", h.xx, h.xy, h.yx, h.yy, n,
                   data.velocities ? kColumnsVelocities : kColumns);
    for (std::size_t i = 0; i < n; ++i) {
      const bool low = p.has_low_parts();
      fmt::format_to(out, "{} {} {} {} {} {}", p.id[i], p.radius[i],
                     format_coordinate(p.x[i], low ? p.x_low[i] : 0.0),
                     format_coordinate(p.y[i], low ? p.y_low[i] : 0.0), p.rotation[i],
                     p.density[i]);
      if (data.velocities) {
        const Velocities& v = *data.velocities;
        fmt::format_to(out, " {} {} {}", v.vx[i], v.vy[i], v.omega[i]);
      }
      fmt::format_to(out, "\n");
    }
    fmt::format_to(out, "end\n");
    os.write(b.data(), static_cast<std::streamsize>(b.size()));
  });
}

}  // namespace granmod::io
