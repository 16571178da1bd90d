#pragma once
// SIGINT / SIGTERM as a stop request for long runs (granmod prepare, granmod run): the handler
// only sets a flag; the library polls it through a callback and ends cleanly (the run writes a
// checkpoint). A second signal restores the default action, so a stuck process can still be
// killed.
#include <csignal>

namespace granmod::cli {

inline volatile std::sig_atomic_t& stop_flag() {
  static volatile std::sig_atomic_t flag = 0;
  return flag;
}

extern "C" inline void granmod_stop_handler(int sig) {
  stop_flag() = 1;
  std::signal(sig, SIG_DFL);
}

/// Installs the handlers; returns the poll function for the library.
inline bool (*install_stop_handlers())() {
  stop_flag() = 0;
  std::signal(SIGINT, granmod_stop_handler);
  std::signal(SIGTERM, granmod_stop_handler);
  return [] { return stop_flag() != 0; };
}

}  // namespace granmod::cli
