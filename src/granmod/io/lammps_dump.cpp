#include "granmod/io/lammps_dump.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/csv.hpp"
#include "granmod/io/lammps_frame.hpp"
#include "granmod/io/text_reader.hpp"

namespace granmod::io {

namespace {

void box_bounds(fmt::memory_buffer& b, const LammpsFrame& f) {
  auto out = std::back_inserter(b);
  if (f.xy == 0.0) {
    fmt::format_to(out, "ITEM: BOX BOUNDS pp pp pp\n0 {}\n0 {}\n-0.5 0.5\n", f.lx, f.ly);
  } else {
    fmt::format_to(out, "ITEM: BOX BOUNDS xy xz yz pp pp pp\n{} {} {}\n0 {} 0\n-0.5 0.5 0\n",
                   std::min(0.0, f.xy), f.lx + std::max(0.0, f.xy), f.xy, f.ly);
  }
}

double at(std::span<const double> v, std::size_t i) {
  return v.empty() ? 0.0 : v[i];
}

void check_span(std::span<const double> v, std::size_t n, const char* what) {
  if (!v.empty() && v.size() != n) {
    throw InputError(fmt::format("dump: {} has {} values for {} particles", what, v.size(), n));
  }
}

}  // namespace

void write_dump_frame(std::ostream& os, std::int64_t step, const packing::Packing& packing,
                      const DumpVectors& vec) {
  const packing::Particles& p = packing.particles;
  const std::size_t n = p.size();
  check_span(vec.vx, n, "vx");
  check_span(vec.vy, n, "vy");
  check_span(vec.omega, n, "omega");
  check_span(vec.fx, n, "fx");
  check_span(vec.fy, n, "fy");
  const LammpsFrame frame = lammps_frame(packing.cell);
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", step, n);
  box_bounds(b, frame);
  fmt::format_to(out, "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz omegaz\n");
  for (std::size_t i = 0; i < n; ++i) {
    const WrappedPosition w = wrap_for_lammps(frame, p.position(i));
    const core::Vec2 v = frame.rotation * core::Vec2{at(vec.vx, i), at(vec.vy, i)};
    const core::Vec2 f = frame.rotation * core::Vec2{at(vec.fx, i), at(vec.fy, i)};
    fmt::format_to(out, "{} 1 {} {} {} 0 {} {} 0 {} {} 0 {}\n", p.id[i], p.radius[i], w.x.x, w.x.y,
                   v.x, v.y, f.x, f.y, at(vec.omega, i));
  }
  os.write(b.data(), static_cast<std::streamsize>(b.size()));
}

std::string dump_frames_through(const std::filesystem::path& path, std::int64_t step) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(fmt::format("cannot open dump file {}", path.string()));
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  static constexpr std::string_view kFrame = "ITEM: TIMESTEP\n";
  const auto fail = [&](std::size_t at, const char* what) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    throw InputError(fmt::format("{}:{}: {}", path.string(), line, what));
  };
  if (!text.empty() && text.compare(0, kFrame.size(), kFrame) != 0) {
    fail(0, "not a LAMMPS dump trajectory (ITEM: TIMESTEP expected)");
  }
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t number = at + kFrame.size();
    const std::size_t eol = text.find('\n', number);
    const std::optional<std::int64_t> s =
        parse_int(text.substr(number, eol == std::string::npos ? eol : eol - number));
    if (!s) fail(number, "dump frame without a step number");
    if (*s > step) return text.substr(0, at);
    const std::size_t next = text.find("\nITEM: TIMESTEP\n", number);
    if (next == std::string::npos) break;
    at = next + 1;
  }
  return text;
}

void write_dump_local_frame(std::ostream& os, std::int64_t step, const core::Cell& cell,
                            const std::vector<Column>& columns) {
  const std::size_t rows =
      columns.empty()
          ? 0
          : columns[0].value_count() / static_cast<std::size_t>(std::max(1, columns[0].components));
  check_columns(columns, rows, "dump local");
  static constexpr const char* kSuffixes[3] = {"[1]", "[2]", "[3]"};
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ENTRIES\n{}\n", step, rows);
  box_bounds(b, lammps_frame(cell));
  fmt::format_to(out, "ITEM: ENTRIES {}\n", fmt::join(flat_column_names(columns, kSuffixes), " "));
  for (std::size_t r = 0; r < rows; ++r) {
    bool first = true;
    for (const Column& c : columns) {
      const auto k = static_cast<std::size_t>(c.components);
      for (std::size_t j = 0; j < k; ++j) {
        fmt::format_to(out, "{}", first ? "" : " ");
        first = false;
        if (c.is_integer()) {
          fmt::format_to(out, "{}", std::get<1>(c.values)[r * k + j]);
        } else {
          fmt::format_to(out, "{}", std::get<0>(c.values)[r * k + j]);
        }
      }
    }
    fmt::format_to(out, "\n");
  }
  os.write(b.data(), static_cast<std::streamsize>(b.size()));
}

void write_dump_local(const std::filesystem::path& path, std::int64_t step, const core::Cell& cell,
                      const std::vector<Column>& columns) {
  write_atomically(path,
                   [&](std::ostream& os) { write_dump_local_frame(os, step, cell, columns); });
}

}  // namespace granmod::io
