#include "granmod/dem/checkpoint.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/dem/neighbour_list.hpp"

namespace granmod::dem {

namespace {

constexpr char kMagic[] = "GRANMOD-CHECKPOINT";

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_ += s;
  }
  void mat(const core::Mat2& m) {
    pod(m.xx);
    pod(m.xy);
    pod(m.yx);
    pod(m.yy);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& path) : in_(bytes), path_(path) {}
  template <class T>
  T pod() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (in_.size() - pos_) / sizeof(T)) fail("array length beyond the end of the file");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n) std::memcpy(v.data(), in_.data() + pos_, v.size() * sizeof(T));
    pos_ += v.size() * sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(static_cast<std::size_t>(n));
    std::string s = in_.substr(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  core::Mat2 mat() {
    core::Mat2 m;
    m.xx = pod<double>();
    m.xy = pod<double>();
    m.yx = pod<double>();
    m.yy = pod<double>();
    return m;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("checkpoint {}: {}", path_, what));
  }

 private:
  void need(std::size_t n) const {
    if (pos_ + n > in_.size()) fail("truncated");
  }
  const std::string& in_;
  std::string path_;
  std::size_t pos_ = 0;
};

}  // namespace

void write_checkpoint(const std::string& path, const State& s, const std::string& note) {
  Writer w;
  w.bytes().append(kMagic, sizeof(kMagic));
  w.pod(static_cast<std::int32_t>(kCheckpointVersion));
  w.vec(s.id);
  w.vec(s.radius);
  w.vec(s.density);
  w.vec(s.x);
  w.vec(s.y);
  w.vec(s.rotation);
  w.vec(s.vx);
  w.vec(s.vy);
  w.vec(s.omega);
  w.vec(s.fx);
  w.vec(s.fy);
  w.vec(s.torque);
  w.mat(s.cell.h());
  w.mat(s.strain_rate);
  w.mat(s.stress);
  const VerletList& l = s.list;
  w.vec(l.row_start);
  w.vec(l.j);
  w.vec(l.shift_index);
  std::vector<std::int32_t> shifts;
  for (const core::ImageShift& sh : l.shifts) {
    shifts.push_back(sh.na);
    shifts.push_back(sh.nb);
  }
  w.vec(shifts);
  w.vec(l.spring);
  w.vec(l.rest);
  w.vec(l.ref_x);
  w.vec(l.ref_y);
  w.mat(l.ref_h);
  w.pod(l.skin);
  w.pod(static_cast<std::uint8_t>(l.frozen));
  w.pod(l.builds);
  w.pod(s.step);
  w.pod(s.time);
  w.pod(static_cast<std::uint8_t>(s.forces_valid));
  w.str(note);
  const std::uint64_t sum = fnv1a(w.bytes());
  w.pod(sum);

  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(fmt::format("cannot write checkpoint {}", tmp));
    f.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    f.flush();
    if (!f) throw InputError(fmt::format("error while writing checkpoint {}", tmp));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(fmt::format("cannot move {} to {}: {}", tmp, path, ec.message()));
}

State read_checkpoint(const std::string& path, std::string* note) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(fmt::format("cannot open checkpoint {}", path));
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  Reader r(bytes, path);
  if (bytes.size() < sizeof(kMagic) + 8 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    r.fail("not a granmod checkpoint");
  }
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (fnv1a(bytes.substr(0, bytes.size() - 8)) != stored) r.fail("checksum mismatch (corrupted)");
  for (std::size_t k = 0; k < sizeof(kMagic); ++k) r.pod<char>();
  const auto version = r.pod<std::int32_t>();
  if (version != kCheckpointVersion) {
    r.fail(fmt::format("format version {} (this build reads {})", version, kCheckpointVersion));
  }
  State s;
  s.id = r.vec<std::int64_t>();
  s.radius = r.vec<double>();
  s.density = r.vec<double>();
  s.x = r.vec<double>();
  s.y = r.vec<double>();
  s.rotation = r.vec<double>();
  s.vx = r.vec<double>();
  s.vy = r.vec<double>();
  s.omega = r.vec<double>();
  s.fx = r.vec<double>();
  s.fy = r.vec<double>();
  s.torque = r.vec<double>();
  s.cell = core::Cell(r.mat());
  s.strain_rate = r.mat();
  s.stress = r.mat();
  VerletList& l = s.list;
  l.row_start = r.vec<std::uint32_t>();
  l.j = r.vec<std::uint32_t>();
  l.shift_index = r.vec<std::uint8_t>();
  const auto shifts = r.vec<std::int32_t>();
  for (std::size_t k = 0; k + 1 < shifts.size(); k += 2) {
    l.shifts.push_back({shifts[k], shifts[k + 1]});
  }
  l.spring = r.vec<double>();
  l.rest = r.vec<double>();
  l.ref_x = r.vec<double>();
  l.ref_y = r.vec<double>();
  l.ref_h = r.mat();
  l.skin = r.pod<double>();
  l.frozen = r.pod<std::uint8_t>() != 0;
  l.builds = r.pod<std::uint64_t>();
  s.step = r.pod<std::int64_t>();
  s.time = r.pod<double>();
  s.forces_valid = r.pod<std::uint8_t>() != 0;
  const std::string text = r.str();
  if (note) *note = text;
  const std::size_t n = s.radius.size();
  const auto bad = [&](std::size_t m) { return m != n; };
  if (bad(s.id.size()) || bad(s.x.size()) || bad(s.y.size()) || bad(s.vx.size()) ||
      bad(s.vy.size()) || bad(s.omega.size()) || bad(s.fx.size()) || bad(s.fy.size()) ||
      bad(s.torque.size()) || bad(s.density.size()) || bad(s.rotation.size())) {
    r.fail("inconsistent particle arrays");
  }
  if (!l.row_start.empty()) {
    if (l.row_start.size() != n + 1 || l.row_start.back() != l.j.size() ||
        l.shift_index.size() != l.j.size() || l.spring.size() != l.j.size()) {
      r.fail("inconsistent neighbour list");
    }
    for (std::uint8_t k : l.shift_index) {
      if (k >= l.shifts.size()) r.fail("bad image-shift index");
    }
    for (std::uint32_t q : l.j) {
      if (q >= n) r.fail("bad neighbour index");
    }
    index_columns(l, n);
  }
  refresh_masses(s);
  return s;
}

}  // namespace granmod::dem
