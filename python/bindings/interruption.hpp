#pragma once
// Ctrl-C and callback errors for a computation that runs without the GIL (granmod.prepare, the
// DEM route of granmod.moduli): the library polls stop(), which at most every 100 ms takes the
// GIL and looks for a pending Python signal; call() runs a Python progress callback under the
// GIL and keeps the exception it raises; after the computation, with the GIL held again,
// rethrow() raises whichever came first.
#include <chrono>
#include <optional>
#include <utility>

#include <pybind11/pybind11.h>

namespace granmod::python {

class Interruption {
 public:
  /// For the library's stop callback: true once a signal is pending or a callback raised.
  bool stop() {
    if (error_) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_poll_ < std::chrono::milliseconds(100)) return false;
    last_poll_ = now;
    pybind11::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) error_.emplace();
    return error_.has_value();
  }

  /// Calls f(make()) under the GIL unless an error is already pending; keeps its exception.
  template <class Make>
  void call(const pybind11::function& f, Make&& make) {
    if (error_) return;
    pybind11::gil_scoped_acquire gil;
    try {
      f(std::forward<Make>(make)());
    } catch (pybind11::error_already_set& e) {
      error_.emplace(std::move(e));
    }
  }

  bool pending() const { return error_.has_value(); }

  /// Raises the pending Python error, if any (GIL held).
  void rethrow() {
    if (error_) throw std::move(*error_);
  }

 private:
  std::optional<pybind11::error_already_set> error_;
  std::chrono::steady_clock::time_point last_poll_ = std::chrono::steady_clock::now();
};

}  // namespace granmod::python
