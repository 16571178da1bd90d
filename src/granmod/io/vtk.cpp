#include "granmod/io/vtk.hpp"

#include <cmath>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"

namespace granmod::io {

namespace {

using Buffer = fmt::memory_buffer;

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A centre wrapped into h [0,1)^2 with the lattice shift n (integers held as doubles, exact for
// any realistic distance): x = wrapped + h n.
struct Wrapped {
  core::Vec2 x;
  double na = 0.0, nb = 0.0;
};

Wrapped wrap(const core::Cell& cell, core::Vec2 x) {
  const core::Vec2 s = cell.to_fractional(x);
  const double na = std::floor(s.x), nb = std::floor(s.y);
  return {x - cell.to_cartesian({na, nb}), na, nb};
}

// `s` as XML character data of a UTF-8 file: every byte of an invalid UTF-8 sequence and every
// control character but tab and newline (not allowed in XML 1.0) becomes '?'.
std::string valid_utf8_text(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = c < 0x80           ? 1
                      : (c >> 5) == 0x6  ? 2
                      : (c >> 4) == 0xe  ? 3
                      : (c >> 3) == 0x1e ? 4
                                         : 0;
    if (c == 0xc0 || c == 0xc1 || c > 0xf4) len = 0;  // overlong or beyond U+10FFFF
    for (std::size_t k = 1; k < len; ++k) {
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) len = 0;
    }
    const bool control = len == 1 && ((c < 0x20 && c != '\t' && c != '\n') || c == 0x7f);
    if (len == 0 || control) {
      out.push_back('?');
      ++i;
    } else {
      out.append(s, i, len);
      i += len;
    }
  }
  return out;
}

void begin_file(Buffer& b, const std::string& note) {
  fmt::format_to(std::back_inserter(b),
                 "<?xml version=\"1.0\"?>\n{}<VTKFile type=\"PolyData\" version=\"1.0\" "
                 "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n",
                 xml_comment(note));
}

void end_file(Buffer& b) {
  fmt::format_to(std::back_inserter(b), "    </Piece>\n  </PolyData>\n</VTKFile>\n");
}

template <class T>
void data_array(Buffer& b, const char* type, const std::string& name, int components,
                const std::vector<T>& values) {
  auto out = std::back_inserter(b);
  fmt::format_to(out, "        <DataArray type=\"{}\" Name=\"{}\"", type, xml_escape(name));
  if (components != 1) fmt::format_to(out, " NumberOfComponents=\"{}\"", components);
  fmt::format_to(out, " format=\"ascii\">\n         ");
  for (const T& v : values) fmt::format_to(out, " {}", v);
  fmt::format_to(out, "\n        </DataArray>\n");
}

void column_array(Buffer& b, const Column& c) {
  if (c.is_integer()) {
    data_array(b, "Int64", c.name, c.components, std::get<1>(c.values));
  } else {
    data_array(b, "Float64", c.name, c.components, std::get<0>(c.values));
  }
}

void points(Buffer& b, const std::vector<core::Vec2>& pts) {
  std::vector<double> xyz;
  xyz.reserve(3 * pts.size());
  for (core::Vec2 p : pts) {
    xyz.push_back(p.x);
    xyz.push_back(p.y);
    xyz.push_back(0.0);
  }
  fmt::format_to(std::back_inserter(b), "      <Points>\n");
  data_array(b, "Float64", "Points", 3, xyz);
  fmt::format_to(std::back_inserter(b), "      </Points>\n");
}

// A cell block (Verts, Lines or Polys) with its connectivity and offsets.
void topology(Buffer& b, const char* tag, const std::vector<std::int64_t>& connectivity,
              const std::vector<std::int64_t>& offsets) {
  fmt::format_to(std::back_inserter(b), "      <{}>\n", tag);
  data_array(b, "Int64", "connectivity", 1, connectivity);
  data_array(b, "Int64", "offsets", 1, offsets);
  fmt::format_to(std::back_inserter(b), "      </{}>\n", tag);
}

void write_buffer(const std::filesystem::path& path, const Buffer& b) {
  write_atomically(
      path, [&](std::ostream& os) { os.write(b.data(), static_cast<std::streamsize>(b.size())); });
}

}  // namespace

std::string xml_comment(const std::string& note) {
  if (note.empty()) return {};
  std::string text = valid_utf8_text(note);
  for (std::size_t k = text.find("--"); k != std::string::npos; k = text.find("--", k)) {
    text.replace(k, 2, "- -");
  }
  return "<!-- " + text + " -->\n";
}

void write_particles_vtp(const std::filesystem::path& path, const packing::Packing& packing,
                         const std::vector<Column>& point_data, const std::string& note) {
  const packing::Particles& p = packing.particles;
  const std::size_t n = p.size();
  check_columns(point_data, n, "particle");
  Buffer b;
  begin_file(b, note);
  fmt::format_to(
      std::back_inserter(b),
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <PointData Scalars=\"radius\">\n",
      n, n);
  data_array(b, "Float64", "radius", 1, p.radius);
  data_array(b, "Int64", "id", 1, p.id);
  for (const Column& c : point_data) column_array(b, c);
  fmt::format_to(std::back_inserter(b), "      </PointData>\n");
  std::vector<core::Vec2> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = wrap(packing.cell, p.position(i)).x;
  points(b, pts);
  std::vector<std::int64_t> conn(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i) + 1;
  }
  topology(b, "Verts", conn, offsets);
  end_file(b);
  write_buffer(path, b);
}

void write_contacts_vtp(const std::filesystem::path& path, const packing::Packing& packing,
                        const packing::ContactNetwork& net, const std::vector<Column>& cell_data,
                        const std::string& note) {
  const packing::Particles& p = packing.particles;
  const std::size_t n = p.size();
  if (net.num_particles != n) {
    throw InputError(
        fmt::format("cannot write '{}': contact network of {} particles for a "
                    "packing of {}",
                    path.string(), net.num_particles, n));
  }
  const std::size_t nc = net.size();
  check_columns(cell_data, nc, "contact");
  std::vector<Wrapped> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = wrap(packing.cell, p.position(i));
  std::vector<core::Vec2> pts(n);  // the wrapped centres, then the ghosts
  for (std::size_t i = 0; i < n; ++i) pts[i] = w[i].x;
  std::vector<double> radius(p.radius);
  std::vector<std::int64_t> id(p.id), ghost(n, 0), conn;
  conn.reserve(2 * nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const std::uint32_t a = net.p[c], q = net.q[c];
    // l = x_q + h s - x_p = w_q + h (n_q + s - n_p) - w_p: q's wrapped centre is the far end of
    // the line only when that combined shift vanishes; otherwise draw to a ghost at w_p + l.
    const double sa = w[q].na + double(net.shift[c].na) - w[a].na;
    const double sb = w[q].nb + double(net.shift[c].nb) - w[a].nb;
    conn.push_back(a);
    if (sa == 0.0 && sb == 0.0) {
      conn.push_back(q);
    } else {
      conn.push_back(static_cast<std::int64_t>(pts.size()));
      pts.push_back(w[a].x + net.branch(c));
      radius.push_back(p.radius[q]);
      id.push_back(p.id[q]);
      ghost.push_back(1);
    }
  }
  const std::size_t npts = pts.size();
  Buffer b;
  begin_file(b, note);
  fmt::format_to(
      std::back_inserter(b),
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n      <PointData Scalars=\"radius\">\n",
      npts, nc);
  data_array(b, "Float64", "radius", 1, radius);
  data_array(b, "Int64", "id", 1, id);
  data_array(b, "Int64", "ghost", 1, ghost);
  fmt::format_to(std::back_inserter(b), "      </PointData>\n      <CellData>\n");
  for (const Column& c : cell_data) column_array(b, c);
  fmt::format_to(std::back_inserter(b), "      </CellData>\n");
  points(b, pts);
  std::vector<std::int64_t> offsets(nc);
  for (std::size_t c = 0; c < nc; ++c) offsets[c] = 2 * static_cast<std::int64_t>(c + 1);
  topology(b, "Lines", conn, offsets);
  end_file(b);
  write_buffer(path, b);
}

void write_cell_vtp(const std::filesystem::path& path, const core::Cell& cell,
                    const std::string& note) {
  const core::Vec2 a = cell.h().col0(), bv = cell.h().col1();
  Buffer b;
  begin_file(b, note);
  fmt::format_to(std::back_inserter(b),
                 "    <Piece NumberOfPoints=\"4\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                 "NumberOfStrips=\"0\" NumberOfPolys=\"1\">\n");
  points(b, {core::Vec2{0.0, 0.0}, a, a + bv, bv});
  topology(b, "Polys", {0, 1, 2, 3}, {4});
  end_file(b);
  write_buffer(path, b);
}

}  // namespace granmod::io
