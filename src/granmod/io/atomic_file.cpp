#include "granmod/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "granmod/core/error.hpp"

namespace granmod::io {

namespace fs = std::filesystem;

namespace {

// When the live process `pid` started (seconds since the epoch, from /proc); nullopt when not
// known.
std::optional<double> process_start(long pid) {
  std::ifstream stat_file(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(stat_file)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');  // after the command name, which may hold spaces
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(text.substr(close + 1));
  std::string field;
  unsigned long long ticks = 0;
  for (int k = 3; k <= 22 && fields >> field; ++k) {  // field 22: start time in clock ticks
    if (k == 22) ticks = std::stoull(field);
  }
  if (ticks == 0) return std::nullopt;
  std::ifstream boot_file("/proc/stat");
  for (std::string line; std::getline(boot_file, line);) {
    if (line.rfind("btime ", 0) == 0) {
      return std::stod(line.substr(6)) +
             static_cast<double>(ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
    }
  }
  return std::nullopt;
}

// Whether the temporary `file` of process `pid` is stale: the process has ended, or it started
// after the file was last written (its PID reused). A live writer's file is never stale.
bool stale_temporary(const fs::path& file, long pid) {
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return true;
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) return false;
  const std::optional<double> start = process_start(pid);
  constexpr double kSlack = 2.0;  // seconds: the boot time is rounded to whole seconds
  return start && static_cast<double>(st.st_mtim.tv_sec) + kSlack < *start;
}

// Removes the stale temporaries ".NAME.tmp-PID-..." of `target` (a process killed before its
// commit or discard). Each directory is listed once per process; its temporaries are
// remembered by target name and removed on that target's next write.
void remove_stale_temporaries(const fs::path& dir, const fs::path& target) {
  static std::mutex mutex;
  static std::map<fs::path, std::map<std::string, std::vector<fs::path>>> listed;
  const std::lock_guard<std::mutex> lock(mutex);
  std::error_code ec;
  const fs::path key = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  auto [it, fresh] = listed.try_emplace(key);
  if (fresh) {
    for (fs::directory_iterator d(dir, ec), end; !ec && d != end; d.increment(ec)) {
      const std::string f = d->path().filename().string();
      const std::size_t tmp = f.rfind(".tmp-");
      if (f.size() < 2 || f[0] != '.' || tmp == std::string::npos || tmp < 2) continue;
      it->second[f.substr(1, tmp - 1)].push_back(d->path());
    }
  }
  auto mine = it->second.find(target.filename().string());
  if (mine == it->second.end()) return;
  const std::string prefix = "." + mine->first + ".tmp-";
  for (const fs::path& file : mine->second) {
    const std::string f = file.filename().string();
    const std::size_t end = f.find('-', prefix.size());
    const std::string digits = f.substr(prefix.size(), end - prefix.size());
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    bool stale = false;
    try {
      stale = stale_temporary(file, std::stol(digits));
    } catch (const std::exception&) {  // an unreadable /proc entry: keep the file
    }
    if (stale) fs::remove(file, ec);
  }
  it->second.erase(mine);
}

// A fresh, exclusively created file name next to `target` (O_EXCL, mode 0666 & ~umask).
fs::path create_temporary(const fs::path& target) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("cannot write '{}': directory '{}' does not exist",
                                 target.string(), dir.string()));
  }
  remove_stale_temporaries(dir, target);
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
