#pragma once
// Packing files of either format: LAMMPS data (lammps_data.hpp) or native (native_format.hpp).
// Reading picks the format from the content (the native magic line, a LAMMPS dump's "ITEM:",
// else LAMMPS data);
// writing picks it from an explicit choice or from the file extension.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "granmod/io/packing_data.hpp"

namespace granmod::io {

enum class PackingFormat { lammps_data, native };

/// Native when the first non-blank line starts with the native magic word, else LAMMPS data.
PackingFormat detect_packing_format(std::string_view text);
/// .data/.lmp -> LAMMPS data, .gmp/.txt -> native, anything else -> nullopt.
std::optional<PackingFormat> format_from_extension(const std::filesystem::path& path);
/// "lammps" or "native"; throws InputError otherwise.
PackingFormat parse_packing_format(std::string_view name);
std::string_view format_name(PackingFormat format);

/// The text of a LAMMPS data or native packing file (told apart by the content); `name`
/// prefixes error messages.
PackingData parse_packing_text(std::string_view text, const std::string& name);

/// Reads a LAMMPS data, native or LAMMPS dump file (told apart by the content: a dump's first
/// line starts with "ITEM:"). `frame` picks a dump's frame (0 the first, negative from the
/// end, lammps_dump_read.hpp); the other formats hold one packing, frame 0 or -1.
PackingData read_packing_file(const std::filesystem::path& path, std::int64_t frame = -1);

/// `note` becomes the LAMMPS title line or the native comment.
void write_packing_file(const std::filesystem::path& path, const PackingData& data,
                        PackingFormat format, const std::string& note = "granmod packing");

}  // namespace granmod::io
