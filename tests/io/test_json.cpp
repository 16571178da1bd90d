// JSON output: provenance keys, the `info` keys of DESIGN.md section 3 in order, agreement with
// GeometryStats, no silent NaN.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "granmod/io/info_json.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/rattlers.hpp"
#include "granmod/version.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;

TEST(Json, ProvenanceKeys) {
  Provenance p;
  p.command = "granmod info x.data --kn 2";
  p.parameters = {{"kn", 2.0}};
  p.seed = 17;
  p.has_stress = true;
  const Json j = provenance_json(p);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"granmod_version", "git_revision", "command",
                                            "parameters", "seed", "sign"}));
  EXPECT_EQ(j["granmod_version"], granmod::version);
  EXPECT_EQ(j["seed"], 17);
  EXPECT_EQ(j["sign"], "tension");
  Provenance q;
  const Json k = provenance_json(q);
  EXPECT_FALSE(k.contains("seed"));
  EXPECT_FALSE(k.contains("sign"));
  EXPECT_TRUE(k["parameters"].is_object());
}

TEST(Json, InfoHasTheDesignKeysFirstAndMatchesTheStats) {
  // A square lattice of touching disks compressed by 1%: 4 contacts per disk.
  packing::Packing p;
  const int m = 6;
  p.cell = core::Cell::rectangle(m * 0.99, m * 0.99);
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < m; ++k)
      p.particles.push_back(i * m + k + 1, 0.5, (i + 0.5) * 0.99, (k + 0.5) * 0.99);
  }
  const auto net = packing::find_contacts(p);
  const auto mask = packing::remove_rattlers(net, 2);
  const auto stats = packing::geometry_stats(p, net, mask, 4);
  const auto stress = packing::overlap_stress(stats.area, net, 2.0);
  const Json j = info_json(stats, stress, 2.0);
  const std::vector<std::string> design = {"particles",
                                           "contacts",
                                           "rattlers",
                                           "load_bearing_contacts",
                                           "coordination_all",
                                           "coordination_load_bearing",
                                           "area",
                                           "area_fraction",
                                           "pressure",
                                           "mean_diameter",
                                           "branch_mean_over_diameter",
                                           "branch_sq_mean_over_diameter_sq"};
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  ASSERT_GE(keys.size(), design.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 12), design);
  EXPECT_EQ(j["contacts"], 2 * m * m);
  EXPECT_DOUBLE_EQ(j["coordination_all"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["branch_mean_over_diameter"].get<double>(), 0.99);
  // Pressure of the overlap springs: each contact pushes with kn * 0.01 over branch 0.99, two
  // contacts per disk, area 0.99^2 per disk: p = 2 * kn * 0.01 * 0.99 / (2 * 0.99^2) * 2 / 2.
  EXPECT_NEAR(j["pressure"].get<double>(), 2.0 * 0.01 / 0.99, 1e-12);
  EXPECT_EQ(j["fabric"].size(), 2u);
}

TEST(Json, NonFiniteValuesBecomeNullWithAWarning) {
  ScratchDir dir;
  Json doc = {{"a", 1.5},
              {"b", {{"c", std::numeric_limits<double>::quiet_NaN()}}},
              {"d", Json::array({1.0, std::numeric_limits<double>::infinity()})}};
  write_json(dir / "r.json", doc);
  const auto back = nlohmann::json::parse(test_support::slurp(dir / "r.json"));
  EXPECT_EQ(back["a"], 1.5);
  EXPECT_TRUE(back["b"]["c"].is_null());
  EXPECT_TRUE(back["d"][1].is_null());
  ASSERT_EQ(back["warnings"].size(), 2u);
  EXPECT_NE(back["warnings"][0].get<std::string>().find("/b/c"), std::string::npos);
  EXPECT_NE(back["warnings"][1].get<std::string>().find("/d/1"), std::string::npos);
}

TEST(Json, DoublesRoundTripExactly) {
  ScratchDir dir;
  const double v = 0.1 + 0.2;
  write_json(dir / "v.json", Json{{"v", v}, {"w", 1.0 / 3.0}});
  const auto back = nlohmann::json::parse(test_support::slurp(dir / "v.json"));
  EXPECT_EQ(back["v"].get<double>(), v);
  EXPECT_EQ(back["w"].get<double>(), 1.0 / 3.0);
  EXPECT_FALSE(back.contains("warnings"));
}

}  // namespace
}  // namespace granmod::io
