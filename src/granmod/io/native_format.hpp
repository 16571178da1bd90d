#pragma once
// The native packing format, version 1 (specified in docs/formats.md): text, every double
// written as fmt's shortest round-trip representation and parsed with std::from_chars, so a
// write/read round trip is bit-exact. Layout:
//
//   granmod-packing 1
//   # comment lines (free text, e.g. provenance)
//   cell <h_xx> <h_xy> <h_yx> <h_yy>          (h: columns are the cell vectors a and b)
//   particles <N>
//   columns id radius x y rotation density [vx vy omega]
//   <N rows>
//   end
#include <filesystem>
#include <string>
#include <string_view>

#include "granmod/io/packing_data.hpp"

namespace granmod::io {

inline constexpr std::string_view kNativeMagic = "granmod-packing";
inline constexpr int kNativeVersion = 1;

PackingData parse_native_packing(std::string_view text, const std::string& name);
PackingData read_native_packing(const std::filesystem::path& path);

/// Writes atomically; each line of `comment` becomes a `# ` line after the magic line.
void write_native_packing(const std::filesystem::path& path, const PackingData& data,
                          const std::string& comment = {});

}  // namespace granmod::io
