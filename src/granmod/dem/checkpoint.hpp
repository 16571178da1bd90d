#pragma once
// Checkpoints: a native, bit-exact binary image of a State (DESIGN.md section 3): particles,
// velocities, forces of the last evaluation, cell and its rate, the measured stress, the Verlet
// list with its springs, rest overlaps and build reference, the step and time. Restoring it and
// continuing with the same parameters gives a trajectory bitwise identical to the uninterrupted
// one. Layout: magic "GRANMOD-CHECKPOINT", format version, then length-prefixed little-endian
// arrays, a free-text `note` (the caller's parameters), and an FNV-1a 64 checksum of everything
// before it. Written to PATH.tmp and renamed, so a crash never leaves a half-written file.
#include <string>

#include "granmod/dem/state.hpp"

namespace granmod::dem {

inline constexpr int kCheckpointVersion = 1;

/// Writes the checkpoint atomically. Throws InputError when the file cannot be written.
void write_checkpoint(const std::string& path, const State& state, const std::string& note = "");

/// Reads a checkpoint; `note` receives the stored note. Throws InputError on a missing,
/// truncated, corrupted or wrong-version file.
State read_checkpoint(const std::string& path, std::string* note = nullptr);

}  // namespace granmod::dem
