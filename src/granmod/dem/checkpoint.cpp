#include "granmod/dem/checkpoint.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/core/hash.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/packing/particles.hpp"

namespace granmod::dem {

namespace {

constexpr char kMagic[] = "GRANMOD-CHECKPOINT";

/// The checksum: FNV-1a 64 from the offset basis that version 1 of the format was written with,
/// which lacks the last digit of FNV's (14695981039346656037); kept, so that files stay readable.
std::uint64_t fnv1a(const char* bytes, std::size_t n) {
  constexpr std::uint64_t kFormatBasis = 1469598103934665603ull;
  return core::fnv1a64(bytes, n, kFormatBasis);
}

}  // namespace

void CheckpointWriter::str(const std::string& s) {
  pod(static_cast<std::uint64_t>(s.size()));
  out_ += s;
}

void CheckpointWriter::mat(const core::Mat2& m) {
  pod(m.xx);
  pod(m.xy);
  pod(m.yx);
  pod(m.yy);
}

void CheckpointWriter::state(const State& s) {
  vec(s.id);
  vec(s.radius);
  vec(s.density);
  vec(s.x);
  vec(s.y);
  vec(s.rotation);
  vec(s.vx);
  vec(s.vy);
  vec(s.omega);
  vec(s.fx);
  vec(s.fy);
  vec(s.torque);
  mat(s.cell.h());
  mat(s.strain_rate);
  mat(s.stress);
  const VerletList& l = s.list;
  vec(l.row_start);
  vec(l.j);
  vec(l.shift_index);
  std::vector<std::int32_t> shifts;
  for (const core::ImageShift& sh : l.shifts) {
    shifts.push_back(sh.na);
    shifts.push_back(sh.nb);
  }
  vec(shifts);
  vec(l.spring);
  vec(l.rest);
  vec(l.ref_x);
  vec(l.ref_y);
  mat(l.ref_h);
  pod(l.skin);
  pod(static_cast<std::uint8_t>(l.frozen));
  pod(l.builds);
  pod(s.step);
  pod(s.time);
  pod(static_cast<std::uint8_t>(s.forces_valid));
}

void CheckpointWriter::save(const std::string& path, const char* magic,
                            std::int32_t version) const {
  std::string bytes(magic, std::strlen(magic) + 1);  // with its terminating zero
  bytes.append(reinterpret_cast<const char*>(&version), sizeof(version));
  bytes += out_;
  const std::uint64_t sum = fnv1a(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&sum), sizeof(sum));
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(fmt::format("cannot write checkpoint {}", tmp));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw InputError(fmt::format("error while writing checkpoint {}", tmp));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(fmt::format("cannot move {} to {}: {}", tmp, path, ec.message()));
}

CheckpointReader::CheckpointReader(const std::string& path, const char* magic, std::int32_t version,
                                   const char* kind)
    : path_(path), kind_(kind) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail("is a directory");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(fmt::format("cannot open {} {}", kind_, path));
  try {
    in_.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  } catch (const std::exception&) {
    fail("read error");
  }
  if (f.bad()) fail("read error");
  const std::size_t head = std::strlen(magic) + 1;
  if (in_.size() < head + sizeof(std::int32_t) + 8 || std::memcmp(in_.data(), magic, head) != 0) {
    fail(fmt::format("not a granmod {} (header {} expected)", kind_, magic));
  }
  end_ = in_.size() - 8;
  std::uint64_t stored;
  std::memcpy(&stored, in_.data() + end_, 8);
  if (fnv1a(in_.data(), end_) != stored) fail("checksum mismatch (corrupted)");
  pos_ = head;
  const auto v = pod<std::int32_t>();
  if (v != version) fail(fmt::format("format version {} (this build reads {})", v, version));
}

std::string CheckpointReader::str() {
  const auto n = pod<std::uint64_t>();
  need(static_cast<std::size_t>(n));
  std::string s = in_.substr(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return s;
}

core::Mat2 CheckpointReader::mat() {
  core::Mat2 m;
  m.xx = pod<double>();
  m.xy = pod<double>();
  m.yx = pod<double>();
  m.yy = pod<double>();
  return m;
}

State CheckpointReader::state() {
  State s;
  s.id = vec<std::int64_t>();
  s.radius = vec<double>();
  s.density = vec<double>();
  s.x = vec<double>();
  s.y = vec<double>();
  s.rotation = vec<double>();
  s.vx = vec<double>();
  s.vy = vec<double>();
  s.omega = vec<double>();
  s.fx = vec<double>();
  s.fy = vec<double>();
  s.torque = vec<double>();
  try {
    s.cell = core::Cell(mat());
  } catch (const InputError& e) {
    fail(fmt::format("cell: {}", e.what()));
  }
  s.strain_rate = mat();
  s.stress = mat();
  VerletList& l = s.list;
  l.row_start = vec<std::uint32_t>();
  l.j = vec<std::uint32_t>();
  l.shift_index = vec<std::uint8_t>();
  const auto shifts = vec<std::int32_t>();
  if (shifts.size() % 2 != 0) fail("image shifts of odd length");
  for (std::size_t k = 0; k + 1 < shifts.size(); k += 2) {
    l.shifts.push_back({shifts[k], shifts[k + 1]});
  }
  l.spring = vec<double>();
  l.rest = vec<double>();
  l.ref_x = vec<double>();
  l.ref_y = vec<double>();
  l.ref_h = mat();
  l.skin = pod<double>();
  l.frozen = pod<std::uint8_t>() != 0;
  l.builds = pod<std::uint64_t>();
  s.step = pod<std::int64_t>();
  s.time = pod<double>();
  s.forces_valid = pod<std::uint8_t>() != 0;
  check_state(s);
  if (!l.row_start.empty()) index_columns(l, s.size());
  refresh_masses(s);
  return s;
}

void CheckpointReader::check_state(const State& s) const {
  const std::size_t n = s.radius.size();
  const auto bad = [&](std::size_t m) { return m != n; };
  if (bad(s.id.size()) || bad(s.x.size()) || bad(s.y.size()) || bad(s.vx.size()) ||
      bad(s.vy.size()) || bad(s.omega.size()) || bad(s.fx.size()) || bad(s.fy.size()) ||
      bad(s.torque.size()) || bad(s.density.size()) || bad(s.rotation.size())) {
    fail("inconsistent particle arrays");
  }
  if (n == 0) {  // an empty state (a progress file's unused search)
    if (!s.list.row_start.empty() || !s.list.j.empty()) fail("neighbour list without particles");
    return;
  }
  // Every value as the readers of packings check it (packing::validate), then the list.
  const packing::Packing pk = to_packing(s);
  try {
    packing::validate(pk, "state");
  } catch (const InputError& e) {
    fail(e.what());
  }
  const auto finite = [](std::initializer_list<double> v) {
    for (double x : v) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite({s.vx[i], s.vy[i], s.omega[i], s.fx[i], s.fy[i], s.torque[i]})) {
      fail(fmt::format("particle {} has a non-finite velocity or force", s.id[i]));
    }
  }
  const auto finite_mat = [&](const core::Mat2& m) { return finite({m.xx, m.xy, m.yx, m.yy}); };
  if (!finite_mat(s.strain_rate) || !finite_mat(s.stress)) fail("non-finite cell rate or stress");
  if (s.step < 0 || !std::isfinite(s.time)) fail(fmt::format("bad step {} or time", s.step));
  const VerletList& l = s.list;
  if (!std::isfinite(l.skin) || l.skin < 0.0) fail("bad neighbour-list skin");
  if (l.row_start.empty()) {
    if (!l.j.empty() || !l.shift_index.empty() || !l.spring.empty() || !l.rest.empty() ||
        l.frozen) {
      fail("neighbour-list data without rows");
    }
    return;
  }
  if (l.frozen && l.rest.size() != l.j.size()) fail("bonded list without rest overlaps");
  if (l.row_start.size() != n + 1 || l.row_start.front() != 0 || l.row_start.back() != l.j.size() ||
      l.shift_index.size() != l.j.size() || l.spring.size() != l.j.size() ||
      (!l.rest.empty() && l.rest.size() != l.j.size()) || l.ref_x.size() != n ||
      l.ref_y.size() != n) {
    fail("inconsistent neighbour list");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (l.row_start[i] > l.row_start[i + 1]) fail("neighbour-list rows not in order");
    for (std::uint32_t k = l.row_start[i]; k < l.row_start[i + 1]; ++k) {
      // a half list: i < j, j ascending within the row
      if (l.j[k] >= n || l.j[k] <= i || (k > l.row_start[i] && l.j[k] <= l.j[k - 1])) {
        fail("bad neighbour index");
      }
      if (l.shift_index[k] >= l.shifts.size()) fail("bad image-shift index");
      if (!std::isfinite(l.spring[k]) || (!l.rest.empty() && !std::isfinite(l.rest[k]))) {
        fail("non-finite contact spring");
      }
    }
    if (!finite({l.ref_x[i], l.ref_y[i]})) fail("non-finite neighbour-list reference");
  }
  if (!finite_mat(l.ref_h) || !(l.ref_h.det() > 0.0)) fail("bad neighbour-list reference cell");
}

void CheckpointReader::finish() const {
  if (pos_ != end_) fail("unexpected data after the record");
}

void CheckpointReader::fail(const std::string& what) const {
  throw InputError(fmt::format("{} {}: {}", kind_, path_, what));
}

void CheckpointReader::need(std::size_t n) const {
  if (n > end_ - pos_) fail("truncated");
}

void write_checkpoint(const std::string& path, const State& s, const std::string& note) {
  CheckpointWriter w;
  w.state(s);
  w.str(note);
  w.save(path, kMagic, kCheckpointVersion);
}

State read_checkpoint(const std::string& path, std::string* note) {
  CheckpointReader r(path, kMagic, kCheckpointVersion);
  State s = r.state();
  if (s.size() == 0) r.fail("no particles");
  const std::string text = r.str();
  r.finish();
  if (note) *note = text;
  return s;
}

}  // namespace granmod::dem
