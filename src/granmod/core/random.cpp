#include "granmod/core/random.hpp"

#include <Random123/philox.h>

#include <cmath>
#include <numbers>

namespace granmod::core {

std::uint64_t RandomStream::bits(std::uint64_t index, std::uint64_t draw) const {
  r123::Philox4x64 rng;
  const r123::Philox4x64::ctr_type ctr = {{index, draw >> 2, 0, 0}};
  const r123::Philox4x64::key_type key = {{seed_, purpose_}};
  const auto out = rng(ctr, key);
  return out.v[draw & 3U];
}

double RandomStream::uniform(std::uint64_t index, std::uint64_t draw) const {
  // (k + 0.5) / 2^53 with k uniform in [0, 2^53): never exactly 0 or 1.
  const std::uint64_t k = bits(index, draw) >> 11;
  return (static_cast<double>(k) + 0.5) * 0x1.0p-53;
}

double RandomStream::normal(std::uint64_t index, std::uint64_t draw) const {
  const double u1 = uniform(index, 2 * draw);
  const double u2 = uniform(index, 2 * draw + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace granmod::core
