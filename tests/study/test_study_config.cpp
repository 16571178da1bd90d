#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/study/study_config.hpp"

using granmod::InputError;
using granmod::study::parse_study_config;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_study_config(text, "study.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StudyConfig, DefaultsAreThePapersGrid) {
  const auto c = parse_study_config("", "empty.toml");
  EXPECT_EQ(c.packing.gamma_targets, (std::vector<double>{3.5, 4.0, 5.0}));
  EXPECT_EQ(c.moduli.kt_over_kn, (std::vector<double>{0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0}));
  EXPECT_EQ(c.packing.particles, 4000u);
}

TEST(StudyConfig, ReadsEverySectionAndIntegersAsReals) {
  const auto c = parse_study_config(R"(
cache = "/tmp/cache"
[packing]
particles = 500
radius_cv = 0.3
gamma_targets = [4, 5.0]
seeds = [3, 4]
[prepare]
friction = 0.5
[moduli]
kt_over_kn = [0.5, 1]
dem_kt_over_kn = [1]
bins = 12
[theory]
shells = [1, 2]
pair_shells = []
[report]
enabled = false
)",
                                    "s.toml");
  EXPECT_EQ(c.packing.particles, 500u);
  EXPECT_DOUBLE_EQ(c.packing.radius_cv, 0.3);
  EXPECT_EQ(c.packing.gamma_targets, (std::vector<double>{4.0, 5.0}));
  EXPECT_EQ(c.packing.seeds, (std::vector<std::uint64_t>{3, 4}));
  EXPECT_DOUBLE_EQ(c.prepare.friction, 0.5);
  EXPECT_EQ(c.moduli.bins, 12u);
  EXPECT_TRUE(c.theory.pair_shells.empty());
  EXPECT_FALSE(c.report.enabled);
  EXPECT_EQ(c.cache, "/tmp/cache");
}

TEST(StudyConfig, ErrorsNameTheFileLineAndKey) {
  EXPECT_NE(
      error_of("[packing]\nparticels = 4\n").find("study.toml:2: unknown key 'packing.particels'"),
      std::string::npos)
      << error_of("[packing]\nparticels = 4\n");
  EXPECT_NE(error_of("[packing]\nparticles = \"many\"\n").find("study.toml:2"), std::string::npos);
  EXPECT_NE(error_of("[packing\n").find("study.toml:1"), std::string::npos);
  EXPECT_NE(error_of("[moduli]\nkt_over_kn = [-1]\n").find("kt/kn"), std::string::npos);
  EXPECT_NE(error_of("[moduli]\ndem_kt_over_kn = [0.9]\n").find("not in moduli.kt_over_kn"),
            std::string::npos);
  EXPECT_NE(error_of("[packing]\ngamma_targets = [2.0]\n").find("outside"), std::string::npos);
  EXPECT_NE(error_of("wrong = 1\n").find("unknown section or key 'wrong'"), std::string::npos);
}

TEST(StudyConfig, ShippedDefaultFileMatchesTheBuiltInDefaults) {
  const auto shipped = granmod::study::read_study_config(GRANMOD_SOURCE_DIR "/configs/study.toml");
  EXPECT_EQ(granmod::study::config_json(shipped), granmod::study::config_json({}));
  // The paper's file differs from the defaults in its size and DEM subset only.
  auto expected = granmod::study::StudyConfig{};
  expected.packing.particles = 50000;
  expected.moduli.dem_kt_over_kn = {0.05, 1.0};
  const auto paper = granmod::study::read_study_config(GRANMOD_SOURCE_DIR "/configs/paper.toml");
  EXPECT_EQ(granmod::study::config_json(paper), granmod::study::config_json(expected));
}

TEST(StudyConfig, ValuesAreRangeCheckedWithoutWrapping) {
  const auto expect_error = [](const std::string& text, const std::string& part) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(part), std::string::npos) << text << " -> '" << e << "'";
    EXPECT_EQ(e.rfind("study.toml", 0), 0u) << e;  // the file first
  };
  // 2^32 + 1 as an int was shell 1
  expect_error("[theory]\nshells = [4294967297]\n", "theory.shells must be at most 2147483647");
  expect_error("[theory]\npair_shells = [4294967297]\n", "theory.pair_shells");
  expect_error("[moduli]\nbins = 18446744073709551615\n", "");  // beyond a TOML integer
  expect_error("[prepare]\nfriction = nan\n", "prepare.friction must be a finite number");
  expect_error("[prepare]\nforce_tolerance = inf\n", "prepare.force_tolerance");
  expect_error("[prepare]\nkt_over_kn = inf\n", "prepare.kt_over_kn");
  expect_error("[prepare]\ntolerance = -inf\n", "prepare.tolerance");
  expect_error("[moduli]\nkt_over_kn = [nan]\n", "moduli.kt_over_kn must hold finite numbers");
  expect_error("[packing]\nparticles = -5\n", "packing.particles must not be negative");
  // out of range after reading: the file is named too
  expect_error("[theory]\nshells = [11]\n", "study.toml: study configuration: theory.shells");
}

TEST(StudyConfig, UnknownKeysAreQuotedShortAndEscaped) {
  const std::string key(300, 'k');
  const std::string e = error_of("[packing]\n" + key + " = 1\n");
  EXPECT_LT(e.size(), 120u) << e;
  EXPECT_NE(e.find("unknown key 'packing.kkk"), std::string::npos) << e;
  EXPECT_NE(e.find("...'"), std::string::npos) << e;
  const std::string esc = error_of("\"a\\u001bb\" = 1\n");
  EXPECT_NE(esc.find("'a\\x1bb'"), std::string::npos) << esc;
}
