#include "granmod/io/packing_file.hpp"

#include <fstream>
#include <string>

#include <fmt/format.h>

#include "granmod/core/error.hpp"
#include "granmod/io/lammps_data.hpp"
#include "granmod/io/lammps_dump_read.hpp"
#include "granmod/io/native_format.hpp"
#include "granmod/io/text_reader.hpp"

namespace granmod::io {

PackingFormat detect_packing_format(std::string_view text) {
  const std::string_view body = trim(text);
  const std::string_view first = body.substr(0, body.find('\n'));
  const auto f = split_fields(first);
  return !f.empty() && f[0] == kNativeMagic ? PackingFormat::native : PackingFormat::lammps_data;
}

std::optional<PackingFormat> format_from_extension(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".data" || ext == ".lmp") return PackingFormat::lammps_data;
  if (ext == ".gmp" || ext == ".txt") return PackingFormat::native;
  return std::nullopt;
}

PackingFormat parse_packing_format(std::string_view name) {
  if (name == "lammps") return PackingFormat::lammps_data;
  if (name == "native") return PackingFormat::native;
  throw InputError(fmt::format("unknown packing format '{}' (use lammps or native)", name));
}

std::string_view format_name(PackingFormat format) {
  return format == PackingFormat::native ? "native" : "lammps";
}

namespace {

bool is_dump_file(const std::filesystem::path& path) {
  std::ifstream in = open_text_file(path);
  std::string line;
  while (std::getline(in, line)) {
    if (!trim(line).empty()) return looks_like_dump(line);
  }
  return false;
}

}  // namespace

PackingData parse_packing_text(std::string_view text, const std::string& name) {
  return detect_packing_format(text) == PackingFormat::native ? parse_native_packing(text, name)
                                                              : parse_lammps_data(text, name);
}

PackingData read_packing_file(const std::filesystem::path& path, std::int64_t frame) {
  if (is_dump_file(path)) return read_dump_frame(path, frame).data;
  if (frame != 0 && frame != -1) {
    throw InputError(fmt::format(
        "{}: frame {} is out of range: not a LAMMPS dump, the file holds one packing (frame 0 "
        "or -1)",
        path.string(), frame));
  }
  return parse_packing_text(read_text_file(path), path.string());
}

void write_packing_file(const std::filesystem::path& path, const PackingData& data,
                        PackingFormat format, const std::string& note) {
  if (format == PackingFormat::native) {
    write_native_packing(path, data, note);
  } else {
    LammpsWriteOptions options;
    options.title = note;
    write_lammps_data(path, data, options);
  }
}

}  // namespace granmod::io
