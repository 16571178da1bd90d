#pragma once
// The one text line that reports the mechanisms of an exact response (moduli, theory exact).
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "granmod/elasticity/floppy.hpp"

namespace granmod::cli {

/// "  1 zero mode (mechanisms) involving particles 3, 4, 7 (ids): ..." when there are any.
inline void print_mechanisms(const elasticity::FloppyReport& modes,
                             const std::vector<std::int64_t>& ids) {
  if (modes.modes == 0) return;
  fmt::print("  {}: moduli and contact forces unaffected, (v, w) the minimum-norm field\n",
             elasticity::zero_mode_summary(modes, ids));
}

}  // namespace granmod::cli
