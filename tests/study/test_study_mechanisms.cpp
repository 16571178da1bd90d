// The study's moduli stage on a network with mechanisms (DESIGN.md section 2): the honeycomb
// lattice (gear mode) gives every method's row, the exact moduli of its closed form
// (tests/elasticity/test_mechanisms.cpp), and a DEM validation that agrees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "../elasticity/test_packings.hpp"
#include "granmod/study/moduli_stage.hpp"

namespace granmod::study {
namespace {

double number(const Cell& c) {
  return std::get<double>(c);
}

TEST(StudyMechanisms, EveryMethodRunsOnAHoneycombLattice) {
  PreparedPacking pp;
  pp.tag = "honeycomb";
  pp.gamma_target = 3.0;
  pp.seed = 1;
  pp.packing = testing::honeycomb_lattice(4, 3);
  const StudyConfig config;
  const ModuliRows rows = moduli_rows(config, pp, 1.0);  // kt/kn = 1: with the DEM validation
  EXPECT_GE(rows.exact.mechanisms.modes, 1u);
  const std::vector<std::string> header = moduli_header();
  const auto column = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const double K = 1.0 / (2.0 * std::sqrt(3.0)), G = 1.0 / (2.0 * std::sqrt(3.0));  // kt = kn
  bool exact = false, dem = false;
  for (const auto& row : rows.moduli) {
    const std::string method = std::get<std::string>(row[column("method")]);
    EXPECT_TRUE(std::isfinite(number(row[column("K")]))) << method;
    if (method == "exact") {
      exact = true;
      EXPECT_NEAR(number(row[column("K")]), K, 1e-9 * K);
      EXPECT_NEAR(number(row[column("G")]), G, 1e-9 * K);
    }
    if (method == "dem") {
      dem = true;
      EXPECT_NEAR(number(row[column("K")]), K, 1e-3 * K);
      EXPECT_NEAR(number(row[column("G")]), G, 1e-3 * K);
    }
  }
  EXPECT_TRUE(exact && dem);
  EXPECT_TRUE(rows.warnings.empty()) << rows.warnings.front();
}

}  // namespace
}  // namespace granmod::study
