#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>
#include <vector>

#include "granmod/core/error.hpp"
#include "granmod/packing/cell_list.hpp"
#include "granmod/packing/contact_network.hpp"
#include "test_helpers.hpp"

using namespace granmod;

namespace {

using Pair = std::tuple<std::uint32_t, std::uint32_t, int, int>;

std::vector<Pair> brute_force_pairs(const packing::Packing& p, double cutoff) {
  std::vector<Pair> out;
  const auto& parts = p.particles;
  for (std::uint32_t i = 0; i < parts.size(); ++i) {
    for (std::uint32_t j = i + 1; j < parts.size(); ++j) {
      const auto mi = p.cell.minimum_image(parts.position(j) - parts.position(i));
      if (core::norm(mi.d) < cutoff) out.emplace_back(i, j, mi.shift.na, mi.shift.nb);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(CellList, MatchesBruteForceOnRandomTiltedCells) {
  std::size_t total_pairs = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const double rmin = 0.2, rmax = seed % 4 == 0 ? 3.0 : 1.0;  // size ratios up to 15
    const double tilt = seed % 5 == 0 ? 6.0 : 0.7;
    const auto p = test_support::random_overlapping_packing(seed, 20 + seed % 60, rmin, rmax, tilt);
    const double cutoff = 2.0 * rmax;
    if (2.0 * cutoff >= p.cell.min_width()) continue;
    std::vector<Pair> found;
    const packing::CellList cells(p.cell, p.particles.x, p.particles.y, cutoff);
    cells.for_each_pair([&](std::uint32_t i, std::uint32_t j, core::Vec2 d, core::ImageShift s) {
      ASSERT_LT(i, j);
      // d is the image given by the shift.
      const core::Vec2 l =
          p.particles.position(j) + p.cell.shift_vector(s) - p.particles.position(i);
      ASSERT_NEAR(l.x, d.x, 1e-9);
      ASSERT_NEAR(l.y, d.y, 1e-9);
      found.emplace_back(i, j, s.na, s.nb);
    });
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, brute_force_pairs(p, cutoff)) << "seed " << seed;
    total_pairs += found.size();
  }
  EXPECT_GT(total_pairs, 10000u);  // the comparison really exercised pairs
}

TEST(CellList, RejectsCellsNarrowerThanTwiceTheCutoff) {
  const auto p = test_support::random_overlapping_packing(1, 10, 0.5, 1.0, 0.0);
  EXPECT_THROW(packing::CellList(p.cell, p.particles.x, p.particles.y, p.cell.min_width() / 1.9),
               InputError);
}

TEST(CellList, RadiusAwarePairsMatchBruteForce) {
  std::size_t total_pairs = 0;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    const double rmax = seed % 3 == 0 ? 4.0 : 1.0;  // size ratios up to 20
    const auto p = test_support::random_overlapping_packing(seed + 5000, 30 + seed % 50, 0.2, rmax,
                                                            seed % 4 == 0 ? 8.0 : 0.5);
    const double gap = 0.1 * static_cast<double>(seed % 3);
    if (2.0 * (2.0 * packing::max_radius(p.particles) + gap) >= p.cell.min_width()) continue;
    std::vector<Pair> found;
    const packing::CellList cells(p.cell, p.particles.x, p.particles.y, p.particles.radius, gap);
    cells.for_each_pair([&](std::uint32_t i, std::uint32_t j, core::Vec2, core::ImageShift s) {
      found.emplace_back(i, j, s.na, s.nb);
    });
    std::sort(found.begin(), found.end());
    std::vector<Pair> brute;
    for (const auto& [i, j, na, nb] : brute_force_pairs(p, 1e300)) {
      const auto l =
          p.particles.position(j) + p.cell.shift_vector({na, nb}) - p.particles.position(i);
      if (core::norm(l) < p.particles.radius[i] + p.particles.radius[j] + gap) {
        brute.emplace_back(i, j, na, nb);
      }
    }
    ASSERT_EQ(found, brute) << "seed " << seed;
    total_pairs += found.size();
  }
  EXPECT_GT(total_pairs, 2000u);
}

TEST(CellList, CentresBillionsOfCellLengthsOutKeepTheirContacts) {
  // The wrap counts of centres 2^31 cell lengths out overflowed an int: the pairs that straddle
  // a count of 2^31 lost their contacts.
  const auto p = test_support::random_overlapping_packing(11, 80, 0.3, 1.0, 0.7);
  const packing::ContactNetwork near = packing::find_contacts(p);
  ASSERT_GT(near.size(), 10u);
  for (const bool low : {false, true}) {  // low parts: the branch vectors from the shifts
    for (const double k : {2147483647.5, 4294967295.5, 68719476735.5}) {
      packing::Packing far = p;
      if (low) far.particles.add_low_parts();
      const core::Mat2& h = p.cell.h();
      for (std::size_t i = 0; i < far.particles.size(); ++i) {
        far.particles.x[i] += k * (h.xx + h.xy);  // k (a + b)
        far.particles.y[i] += k * (h.yx + h.yy);
      }
      const packing::ContactNetwork net = packing::find_contacts(far);
      ASSERT_EQ(net.size(), near.size()) << "offset " << k << (low ? " with low parts" : "");
      for (std::size_t c = 0; c < net.size(); ++c) {
        EXPECT_EQ(net.p[c], near.p[c]);
        EXPECT_EQ(net.q[c], near.q[c]);
        EXPECT_EQ(net.shift[c], near.shift[c]) << "offset " << k;
        EXPECT_NEAR(net.length[c], near.length[c], 1e-3);
      }
    }
  }
}

TEST(CellList, RefusesCentresBeyondTwoToThe52CellLengths) {
  auto p = test_support::random_overlapping_packing(3, 20, 0.3, 1.0, 0.0);
  p.particles.x[0] = 1e300;
  EXPECT_THROW(packing::find_contacts(p), InputError);
}
