#pragma once
// The checkpoint and progress harnesses fuzz the body of a record (dem/checkpoint.hpp: magic,
// version, body, checksum): the harness writes the body through CheckpointWriter, which adds
// the header and a valid checksum, so mutations reach the decoding instead of stopping at the
// checksum. The header is taken from a file written by the library itself.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>

#include "granmod/dem/checkpoint.hpp"

namespace granmod::fuzz {

struct RecordHeader {
  std::string magic;
  std::int32_t version = 0;
};

inline std::string read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// Magic (up to its terminating zero) and version of a record file.
inline RecordHeader header_of(const std::string& bytes) {
  const std::size_t zero = bytes.find('\0');
  if (zero == std::string::npos || bytes.size() < zero + 1 + sizeof(std::int32_t) + 8) {
    throw std::runtime_error("not a record file");
  }
  RecordHeader h{bytes.substr(0, zero), 0};
  std::memcpy(&h.version, bytes.data() + zero + 1, sizeof(h.version));
  return h;
}

/// The body of a record file: without header and checksum.
inline std::string body_of(const std::string& bytes) {
  const std::size_t start = bytes.find('\0') + 1 + sizeof(std::int32_t);
  return bytes.substr(start, bytes.size() - 8 - start);
}

/// Writes header, body and checksum to path.
inline void write_record(const std::string& path, const RecordHeader& h, std::string_view body) {
  dem::CheckpointWriter w;
  for (char c : body) w.pod(c);
  w.save(path, h.magic.c_str(), h.version);
}

}  // namespace granmod::fuzz
