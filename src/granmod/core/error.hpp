#pragma once
// Errors thrown by the library. The CLI turns them into one-line messages and exit codes.
#include <stdexcept>
#include <string>

namespace granmod {

/// Bad input: a malformed file, an invalid parameter, an impossible target.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A computation that cannot deliver a correct answer (floppy network, no convergence).
class ComputeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granmod
