#include "granmod/study/study_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include <toml++/toml.h>

#include "granmod/core/error.hpp"
#include "granmod/io/text_reader.hpp"

namespace granmod::study {

namespace {

std::string where(const std::string& name, const toml::node& node) {
  const auto& src = node.source();
  return fmt::format("{}:{}", name, src.begin.line);
}

/// Reads every key of `table` through `fields`; unknown keys are errors.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string section, std::string name)
      : table_(table), section_(std::move(section)), name_(std::move(name)) {}

  template <class T>
  void scalar(const char* key, T& out) {
    seen_.insert(key);
    const toml::node* node = table_.get(key);
    if (node == nullptr) return;
    if constexpr (std::is_same_v<T, bool>) {
      out = value<bool>(*node, key);
    } else if constexpr (std::is_same_v<T, std::string>) {
      out = value<std::string>(*node, key);
    } else if constexpr (std::is_integral_v<T>) {
      out = integer<T>(*node, key, value<std::int64_t>(*node, key));
    } else {
      if (node->is_integer()) {
        out = static_cast<T>(node->as_integer()->get());
      } else {
        out = value<double>(*node, key);
        if (!std::isfinite(out)) fail(*node, key, "must be a finite number");
      }
    }
  }

  template <class T>
  void array(const char* key, std::vector<T>& out) {
    seen_.insert(key);
    const toml::node* node = table_.get(key);
    if (node == nullptr) return;
    const toml::array* arr = node->as_array();
    if (arr == nullptr) fail(*node, key, "must be an array");
    out.clear();
    for (const toml::node& item : *arr) {
      if constexpr (std::is_integral_v<T>) {
        const auto* v = item.as_integer();
        if (v == nullptr) fail(item, key, "must hold non-negative integers");
        out.push_back(integer<T>(item, key, v->get()));
      } else {
        if (item.is_integer()) {
          out.push_back(static_cast<T>(item.as_integer()->get()));
        } else if (item.is_floating_point()) {
          const double x = item.as_floating_point()->get();
          if (!std::isfinite(x)) fail(item, key, "must hold finite numbers");
          out.push_back(x);
        } else {
          fail(item, key, "must hold numbers");
        }
      }
    }
  }

  void finish() const {
    for (const auto& [key, node] : table_) {
      if (!seen_.count(std::string(key.str()))) {
        throw InputError(fmt::format("{}: unknown key '{}{}'", where(name_, node),
                                     section_.empty() ? "" : section_ + ".",
                                     io::excerpt(key.str())));
      }
    }
  }

 private:
  template <class T>
  T value(const toml::node& node, const char* key) const {
    const auto v = node.value_exact<T>();
    if (!v) {
      fail(node, key,
           std::is_same_v<T, bool>          ? "must be true or false"
           : std::is_same_v<T, std::string> ? "must be a string"
                                            : "must be a number");
    }
    return *v;
  }
  /// v as T: not negative, not beyond T's range (no wrapping, e.g. 2^32 + 1 to 1).
  template <class T>
  T integer(const toml::node& node, const char* key, std::int64_t v) const {
    if (v < 0) fail(node, key, "must not be negative");
    if (static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
      fail(node, key, fmt::format("must be at most {}", std::numeric_limits<T>::max()).c_str());
    }
    return static_cast<T>(v);
  }
  [[noreturn]] void fail(const toml::node& node, const char* key, const char* what) const {
    throw InputError(fmt::format("{}: {}.{} {}", where(name_, node), section_, key, what));
  }

  const toml::table& table_;
  std::string section_;
  std::string name_;
  std::set<std::string> seen_;
};

const toml::table* section(const toml::table& root, const char* key, const std::string& name) {
  const toml::node* node = root.get(key);
  if (node == nullptr) return nullptr;
  if (!node->is_table()) {
    throw InputError(fmt::format("{}: '{}' must be a table ([{}])", where(name, *node), key, key));
  }
  return node->as_table();
}

}  // namespace

StudyConfig parse_study_config(const std::string& text, const std::string& name) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: {}", name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  StudyConfig c;
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    if (k != "packing" && k != "prepare" && k != "moduli" && k != "theory" && k != "report" &&
        k != "cache") {
      throw InputError(
          fmt::format("{}: unknown section or key '{}'", where(name, node), io::excerpt(k)));
    }
  }
  if (const auto* t = section(root, "packing", name)) {
    TableReader r(*t, "packing", name);
    r.scalar("particles", c.packing.particles);
    r.scalar("radius_cv", c.packing.radius_cv);
    r.scalar("gas_area_fraction", c.packing.gas_area_fraction);
    r.array("gamma_targets", c.packing.gamma_targets);
    r.array("seeds", c.packing.seeds);
    r.finish();
  }
  if (const auto* t = section(root, "prepare", name)) {
    TableReader r(*t, "prepare", name);
    r.scalar("tolerance", c.prepare.tolerance);
    r.scalar("friction", c.prepare.friction);
    r.scalar("kt_over_kn", c.prepare.kt_over_kn);
    r.scalar("force_tolerance", c.prepare.force_tolerance);
    r.scalar("max_steps", c.prepare.max_steps);
    r.finish();
  }
  if (const auto* t = section(root, "moduli", name)) {
    TableReader r(*t, "moduli", name);
    r.array("kt_over_kn", c.moduli.kt_over_kn);
    r.array("dem_kt_over_kn", c.moduli.dem_kt_over_kn);
    r.scalar("eps0", c.moduli.eps0);
    r.scalar("dem_force_tolerance", c.moduli.dem_force_tolerance);
    r.scalar("bins", c.moduli.bins);
    r.finish();
  }
  if (const auto* t = section(root, "theory", name)) {
    TableReader r(*t, "theory", name);
    r.array("shells", c.theory.shells);
    r.array("pair_shells", c.theory.pair_shells);
    r.finish();
  }
  if (const auto* t = section(root, "report", name)) {
    TableReader r(*t, "report", name);
    r.scalar("enabled", c.report.enabled);
    r.scalar("python", c.report.python);
    r.scalar("scripts", c.report.scripts);
    r.scalar("picture_kt_over_kn", c.report.picture_kt_over_kn);
    r.finish();
  }
  if (const toml::node* node = root.get("cache")) {
    const auto v = node->value_exact<std::string>();
    if (!v) {
      throw InputError(fmt::format("{}: cache must be a string (a folder)", where(name, *node)));
    }
    c.cache = *v;
  }
  try {
    validate_config(c);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", name, e.what()));
  }
  return c;
}

StudyConfig read_study_config(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the configuration file", path.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_study_config(ss.str(), path.string());
}

void validate_config(const StudyConfig& c) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("study configuration: " + what);
  };
  require(c.packing.particles >= 100, "packing.particles must be at least 100");
  require(c.packing.radius_cv >= 0.0 && c.packing.radius_cv < 2.0,
          "packing.radius_cv must lie in [0, 2)");
  require(c.packing.gas_area_fraction > 0.05 && c.packing.gas_area_fraction < 0.6,
          "packing.gas_area_fraction must lie in (0.05, 0.6)");
  require(!c.packing.gamma_targets.empty(), "packing.gamma_targets must not be empty");
  for (double g : c.packing.gamma_targets) {
    require(g >= 3.0 && g <= 6.0, fmt::format("Gamma target {} outside [3, 6]", g));
  }
  require(std::set<double>(c.packing.gamma_targets.begin(), c.packing.gamma_targets.end()).size() ==
              c.packing.gamma_targets.size(),
          "packing.gamma_targets has duplicates");
  require(!c.packing.seeds.empty(), "packing.seeds must not be empty");
  require(std::set<std::uint64_t>(c.packing.seeds.begin(), c.packing.seeds.end()).size() ==
              c.packing.seeds.size(),
          "packing.seeds has duplicates");
  require(c.prepare.tolerance > 0.0 && std::isfinite(c.prepare.tolerance),
          "prepare.tolerance must be a positive finite number");
  require(c.prepare.force_tolerance > 0.0 && std::isfinite(c.prepare.force_tolerance),
          "prepare.force_tolerance must be a positive finite number");
  require(c.prepare.max_steps > 0, "prepare.max_steps must be positive");
  require(c.prepare.kt_over_kn >= 0.0 && std::isfinite(c.prepare.kt_over_kn),
          "prepare.kt_over_kn must be a finite number >= 0");
  require(std::isfinite(c.prepare.friction),
          "prepare.friction must be a finite number (< 0: chosen from the target)");
  require(!c.moduli.kt_over_kn.empty(), "moduli.kt_over_kn must not be empty");
  for (double r : c.moduli.kt_over_kn) {
    require(r > 0.0 && r <= 10.0, fmt::format("kt/kn = {} outside (0, 10]", r));
  }
  for (double r : c.moduli.dem_kt_over_kn) {
    require(std::find(c.moduli.kt_over_kn.begin(), c.moduli.kt_over_kn.end(), r) !=
                c.moduli.kt_over_kn.end(),
            fmt::format("moduli.dem_kt_over_kn {} is not in moduli.kt_over_kn", r));
  }
  require(c.moduli.eps0 > 0.0 && c.moduli.eps0 < 0.01, "moduli.eps0 must lie in (0, 0.01)");
  require(c.moduli.dem_force_tolerance > 0.0 && c.moduli.dem_force_tolerance < 1e-3,
          "moduli.dem_force_tolerance must lie in (0, 1e-3)");
  require(c.moduli.bins >= 2 && c.moduli.bins <= 3600, "moduli.bins must lie in [2, 3600]");
  for (int m : c.theory.shells) require(m >= 1 && m <= 10, "theory.shells must lie in [1, 10]");
  for (int m : c.theory.pair_shells) {
    require(m >= 1 && m <= 10, "theory.pair_shells must lie in [1, 10]");
  }
}

io::Json config_json(const StudyConfig& c) {
  return io::Json{{"packing",
                   {{"particles", c.packing.particles},
                    {"radius_cv", c.packing.radius_cv},
                    {"gas_area_fraction", c.packing.gas_area_fraction},
                    {"gamma_targets", c.packing.gamma_targets},
                    {"seeds", c.packing.seeds}}},
                  {"prepare",
                   {{"tolerance", c.prepare.tolerance},
                    {"friction", c.prepare.friction},
                    {"kt_over_kn", c.prepare.kt_over_kn},
                    {"force_tolerance", c.prepare.force_tolerance},
                    {"max_steps", c.prepare.max_steps}}},
                  {"moduli",
                   {{"kt_over_kn", c.moduli.kt_over_kn},
                    {"dem_kt_over_kn", c.moduli.dem_kt_over_kn},
                    {"eps0", c.moduli.eps0},
                    {"dem_force_tolerance", c.moduli.dem_force_tolerance},
                    {"bins", c.moduli.bins}}},
                  {"theory", {{"shells", c.theory.shells}, {"pair_shells", c.theory.pair_shells}}},
                  {"report",
                   {{"enabled", c.report.enabled},
                    {"python", c.report.python},
                    {"scripts", c.report.scripts},
                    {"picture_kt_over_kn", c.report.picture_kt_over_kn}}},
                  {"cache", c.cache.string()}};
}

}  // namespace granmod::study
