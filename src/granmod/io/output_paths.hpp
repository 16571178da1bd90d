#pragma once
// The files one command reads and writes, checked before any work is done (docs/cli.md,
// "What a command guarantees"): every output location can be written (its directory exists and
// is writable, the path is not a directory nor a device), and no output is the same file as
// another output or as an input. Paths are compared resolved: two existing paths by
// st_dev/st_ino (hard and symbolic links included), otherwise by their resolved directory and
// name.
#include <filesystem>
#include <string>
#include <vector>

namespace granmod::io {

/// A path with the name the user knows it by, e.g. {"--json", "x.json"} or
/// {"the input packing", "p.data"}. An empty path (option not given) is skipped.
struct NamedPath {
  std::string role;
  std::filesystem::path path;
};

/// Whether a and b name the same file (see above).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Throws InputError ("<role>: cannot write '<path>': ...") unless the file can be written:
/// its directory exists and is writable (an empty file is created there and removed), and the
/// path is not a directory or another non-regular file (a device, a FIFO).
void check_writable(const NamedPath& output);

/// check_writable for every output, then InputError "<role> and <role> are the same file
/// (<path>)" when two outputs, or an output and an input, are the same file.
void check_output_paths(const std::vector<NamedPath>& outputs,
                        const std::vector<NamedPath>& inputs = {});

/// A directory to be created with any missing parents (`study -o DIR`): InputError unless it is
/// a writable directory or can be created (no part of it an existing non-directory, the
/// nearest existing parent writable).
void check_output_directory(const NamedPath& directory);

}  // namespace granmod::io
