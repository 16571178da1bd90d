#pragma once
// Counter-based random streams (Random123 Philox4x64-10, Salmon et al. 2011): every value is a
// pure function of (seed, purpose, index, draw), so results do not depend on thread count,
// iteration order, machine or compiler. The distributions are implemented here (no std::
// distributions, whose algorithms are implementation-defined).
#include <cstdint>

namespace granmod::core {

/// What a stream is used for; distinct purposes give independent streams for one seed.
enum class StreamPurpose : std::uint64_t {
  radii = 1,
  placement = 2,
  velocities = 3,
  shuffle = 4,
  test = 99,
};

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, StreamPurpose purpose)
      : seed_(seed), purpose_(static_cast<std::uint64_t>(purpose)) {}

  /// 64 random bits for (index, draw).
  std::uint64_t bits(std::uint64_t index, std::uint64_t draw) const;
  /// Uniform on the open interval (0, 1), 53-bit resolution.
  double uniform(std::uint64_t index, std::uint64_t draw) const;
  /// Standard normal by the Box-Muller transform of two uniforms (draws 2k and 2k+1).
  double normal(std::uint64_t index, std::uint64_t draw) const;

  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t purpose_;
};

}  // namespace granmod::core
