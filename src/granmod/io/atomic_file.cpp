#include "granmod/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::io {

namespace fs = std::filesystem;

namespace {

// A fresh, exclusively created file name next to `target` (O_EXCL, mode 0666 & ~umask).
fs::path create_temporary(const fs::path& target) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("cannot write '{}': directory '{}' does not exist",
                                 target.string(), dir.string()));
  }
  const auto stamp =
      static_cast<unsigned long long>(std::chrono::steady_clock::now().time_since_epoch().count());
  for (unsigned attempt = 0; attempt < 100; ++attempt) {
    fs::path tmp = dir / fmt::format(".{}.tmp-{}-{:x}-{}", target.filename().string(),
                                     static_cast<long>(::getpid()), stamp, attempt);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return tmp;
    }
    if (errno != EEXIST) {
      throw InputError(fmt::format("cannot write '{}': {}", target.string(), std::strerror(errno)));
    }
  }
  throw InputError(fmt::format("cannot write '{}': no free temporary file name", target.string()));
}

}  // namespace

AtomicFile::AtomicFile(fs::path target, Mode mode)
    : target_(std::move(target)), temporary_(create_temporary(target_)) {
  std::error_code ec;
  if (mode == Mode::append && fs::exists(target_, ec)) {
    fs::copy_file(target_, temporary_, fs::copy_options::overwrite_existing, ec);
    if (ec) {
      discard();
      throw InputError(fmt::format("cannot append to '{}': {}", target_.string(), ec.message()));
    }
    out_.open(temporary_, std::ios::binary | std::ios::app);
  } else {
    out_.open(temporary_, std::ios::binary | std::ios::trunc);
  }
  if (!out_) {
    discard();
    throw InputError(fmt::format("cannot write '{}'", target_.string()));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

void AtomicFile::discard() noexcept {
  if (out_.is_open()) out_.close();
  std::error_code ec;
  fs::remove(temporary_, ec);
}

void AtomicFile::commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good || out_.fail()) {
    discard();
    throw InputError(fmt::format("cannot write '{}': write failed", target_.string()));
  }
  std::error_code ec;
  fs::rename(temporary_, target_, ec);
  if (ec) {
    discard();
    throw InputError(fmt::format("cannot write '{}': {}", target_.string(), ec.message()));
  }
  committed_ = true;
}

void write_atomically(const fs::path& target, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(target);
  write(file.stream());
  file.commit();
}

}  // namespace granmod::io
