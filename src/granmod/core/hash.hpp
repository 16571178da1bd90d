#pragma once
// FNV-1a, 64 bit (Fowler, Noll, Vo; http://www.isthe.com/chongo/tech/comp/fnv/): the checksum of
// the checkpoint files and the content keys of the study's packing cache and of the
// preparation's progress file. Not cryptographic: it detects damage, not tampering.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace granmod::core {

inline constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ull;
inline constexpr std::uint64_t kFnvPrime = 1099511628211ull;

/// Hash of n bytes, continuing from h (the offset basis for a fresh hash).
inline std::uint64_t fnv1a64(const void* bytes, std::size_t n, std::uint64_t h = kFnvOffsetBasis) {
  const auto* b = static_cast<const unsigned char*>(bytes);
  for (std::size_t k = 0; k < n; ++k) {
    h ^= b[k];
    h *= kFnvPrime;
  }
  return h;
}

inline std::uint64_t fnv1a64(std::string_view s, std::uint64_t h = kFnvOffsetBasis) {
  return fnv1a64(s.data(), s.size(), h);
}

/// Continues h over the bytes of an array of plain values.
template <class T>
std::uint64_t fnv1a64(const std::vector<T>& v, std::uint64_t h) {
  return fnv1a64(v.data(), v.size() * sizeof(T), h);
}

}  // namespace granmod::core
