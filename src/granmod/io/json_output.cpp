#include "granmod/io/json_output.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granmod/io/atomic_file.hpp"
#include "granmod/version.hpp"

namespace granmod::io {

Json provenance_json(const Provenance& p) {
  Json j = Json::object();
  j["granmod_version"] = granmod::version;
  j["git_revision"] = granmod::git_revision;
  if (!p.force_loops.empty()) j["force_loops"] = p.force_loops;
  j["command"] = p.command;
  j["parameters"] = p.parameters.is_null() ? Json::object() : p.parameters;
  if (p.seed) j["seed"] = *p.seed;
  if (p.has_stress) j["sign"] = "tension";
  return j;
}

namespace {

std::string escape_pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

void scan(Json& node, const std::string& pointer, std::vector<std::string>& found) {
  if (node.is_number_float()) {
    const double v = node.get<double>();
    if (!std::isfinite(v)) {
      found.push_back(fmt::format("{}: {}", pointer.empty() ? "/" : pointer, v));
      node = nullptr;
    }
  } else if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      scan(it.value(), pointer + "/" + escape_pointer_token(it.key()), found);
    }
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      scan(node[i], fmt::format("{}/{}", pointer, i), found);
    }
  }
}

}  // namespace

std::vector<std::string> replace_non_finite(Json& doc) {
  std::vector<std::string> found;
  scan(doc, "", found);
  return found;
}

void write_json(const std::filesystem::path& path, Json doc) {
  const std::vector<std::string> bad = replace_non_finite(doc);
  if (!bad.empty()) {
    Json& warnings = doc["warnings"];
    if (!warnings.is_array()) warnings = Json::array();
    for (const std::string& b : bad) warnings.push_back("non-finite value written as null at " + b);
  }
  write_atomically(path, [&](std::ostream& os) { os << doc.dump(2) << '\n'; });
}

}  // namespace granmod::io
