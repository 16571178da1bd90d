#include "granmod/io/output_paths.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::io {

namespace fs = std::filesystem;

namespace {

fs::path directory_of(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

// The resolved absolute path: symbolic links of the existing part followed, "." and ".."
// removed.
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p, ec).lexically_normal() : r;
}

// An empty file created and removed in `dir`: the one test that a write will succeed (root
// passes access(2) on any directory, and a read-only file system shows only on creation).
int probe_directory(const fs::path& dir) {
  for (unsigned attempt = 0; attempt < 100; ++attempt) {
    const fs::path probe =
        dir / fmt::format(".granmod-probe-{}-{}", static_cast<long>(::getpid()), attempt);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd >= 0) {
      ::close(fd);
      ::unlink(probe.c_str());
      return 0;
    }
    if (errno != EEXIST) return errno;
  }
  return EEXIST;
}

std::string prefix(const std::string& role) {
  return role.empty() ? std::string() : role + ": ";
}

std::string shown(const fs::path& a, const fs::path& b) {
  return a == b ? a.string() : fmt::format("{} and {}", a.string(), b.string());
}

}  // namespace

bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {};
  struct stat sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  return resolved(a) == resolved(b);
}

void check_writable(const NamedPath& out) {
  const fs::path& p = out.path;
  if (p.empty()) throw InputError(prefix(out.role) + "empty output file name");
  const fs::path dir = directory_of(p);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("{}cannot write '{}': directory '{}' does not exist",
                                 prefix(out.role), p.string(), dir.string()));
  }
  const fs::file_status st = fs::status(p, ec);
  if (fs::is_directory(st)) {
    throw InputError(
        fmt::format("{}cannot write '{}': is a directory", prefix(out.role), p.string()));
  }
  // the temporary would be renamed over it: /dev/null would become a regular file
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw InputError(
        fmt::format("{}cannot write '{}': not a regular file", prefix(out.role), p.string()));
  }
  if (const int err = probe_directory(dir)) {
    throw InputError(fmt::format("{}cannot write '{}': directory '{}' is not writable ({})",
                                 prefix(out.role), p.string(), dir.string(), std::strerror(err)));
  }
}

void check_output_paths(const std::vector<NamedPath>& outputs,
                        const std::vector<NamedPath>& inputs) {
  for (const NamedPath& o : outputs) {
    if (!o.path.empty()) check_writable(o);
  }
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& a = outputs[i];
    if (a.path.empty()) continue;
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      const NamedPath& b = outputs[j];
      if (!b.path.empty() && same_file(a.path, b.path)) {
        throw InputError(
            fmt::format("{} and {} are the same file ({})", a.role, b.role, shown(a.path, b.path)));
      }
    }
    for (const NamedPath& in : inputs) {
      if (!in.path.empty() && same_file(a.path, in.path)) {
        throw InputError(fmt::format("{} and {} are the same file ({})", a.role, in.role,
                                     shown(a.path, in.path)));
      }
    }
  }
}

void check_output_directory(const NamedPath& d) {
  if (d.path.empty()) throw InputError(prefix(d.role) + "empty directory name");
  // the nearest existing part of the path must be a directory, and writable unless it is d
  fs::path existing = d.path;
  std::error_code ec;
  while (!fs::exists(existing, ec) && existing.has_parent_path() &&
         existing.parent_path() != existing) {
    existing = existing.parent_path();
  }
  if (!fs::exists(existing, ec)) existing = ".";
  if (!fs::is_directory(existing, ec)) {
    throw InputError(fmt::format("{}cannot create directory '{}': '{}' is not a directory",
                                 prefix(d.role), d.path.string(), existing.string()));
  }
  if (const int err = probe_directory(existing)) {
    throw InputError(fmt::format("{}cannot write in '{}': directory '{}' is not writable ({})",
                                 prefix(d.role), d.path.string(), existing.string(),
                                 std::strerror(err)));
  }
}

}  // namespace granmod::io
