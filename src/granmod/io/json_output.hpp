#pragma once
// JSON result files with provenance (DESIGN.md section 3: every file carries granmod_version,
// command, parameters and seed where one is used; `sign: "tension"` where stresses appear).
// Non-finite numbers are never written silently: they become null and a `warnings` entry names
// each of them by its JSON pointer.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granmod::io {

using Json = nlohmann::ordered_json;

struct Provenance {
  std::string command;                // the full command line
  Json parameters = Json::object();   // resolved parameters
  std::optional<std::uint64_t> seed;  // where one is used
  bool has_stress = false;            // adds sign: "tension"
  std::string force_loops;            // the DEM force loops of this CPU (dem::automatic_loops_name)
};

/// granmod_version, git_revision, [force_loops], command, parameters, [seed], [sign].
Json provenance_json(const Provenance& provenance);

/// Replaces every NaN/inf number in `doc` by null; returns "<pointer>: <value>" for each.
std::vector<std::string> replace_non_finite(Json& doc);

/// Writes `doc` (indented) atomically, after replace_non_finite; the replaced values are listed
/// in a top-level `warnings` array.
void write_json(const std::filesystem::path& path, Json doc);

}  // namespace granmod::io
