#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <tuple>

#include "granmod/core/error.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/random_gas.hpp"
#include "test_helpers.hpp"

using namespace granmod;
using packing::ContactNetwork;

namespace {

// A contact keyed by particle ids with its branch vector, for comparing networks.
using Keyed = std::tuple<std::int64_t, std::int64_t, double, double>;

std::vector<Keyed> keyed(const packing::Packing& p, const ContactNetwork& net) {
  std::vector<Keyed> out;
  for (std::size_t c = 0; c < net.size(); ++c) {
    std::int64_t a = p.particles.id[net.p[c]], b = p.particles.id[net.q[c]];
    core::Vec2 l = net.branch(c);
    if (a > b) {
      std::swap(a, b);
      l = -l;
    }
    out.emplace_back(a, b, l.x, l.y);
  }
  std::sort(out.begin(), out.end());
  return out;
}

packing::Packing dense_random(std::uint64_t seed) {
  // Overlapping disks at high density: many contacts, many crossing the boundary.
  return test_support::random_overlapping_packing(seed, 400, 0.4, 0.9, 0.4);
}

void expect_same_contacts(const std::vector<Keyed>& a, const std::vector<Keyed>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::get<0>(a[k]), std::get<0>(b[k]));
    ASSERT_EQ(std::get<1>(a[k]), std::get<1>(b[k]));
    ASSERT_NEAR(std::get<2>(a[k]), std::get<2>(b[k]), tol);
    ASSERT_NEAR(std::get<3>(a[k]), std::get<3>(b[k]), tol);
  }
}

}  // namespace

TEST(ContactNetwork, GeometryOfEveryContact) {
  const auto p = dense_random(3);
  const ContactNetwork net = packing::find_contacts(p);
  ASSERT_GT(net.size(), 100u);
  for (std::size_t c = 0; c < net.size(); ++c) {
    EXPECT_LT(net.p[c], net.q[c]);
    if (c > 0) {
      EXPECT_TRUE(std::tie(net.p[c - 1], net.q[c - 1]) < std::tie(net.p[c], net.q[c]));
    }
    EXPECT_GT(net.overlap[c], 0.0);
    EXPECT_NEAR(net.overlap[c],
                p.particles.radius[net.p[c]] + p.particles.radius[net.q[c]] - net.length[c], 1e-12);
    const core::Vec2 n = net.normal(c), t = net.tangent(c);
    EXPECT_NEAR(core::norm(n), 1.0, 1e-14);
    EXPECT_NEAR(core::dot(n, t), 0.0, 1e-14);
    EXPECT_NEAR(core::cross(n, t), 1.0, 1e-14);  // t is n turned counter-clockwise
    EXPECT_GE(net.theta[c], 0.0);
    EXPECT_LT(net.theta[c], std::numbers::pi);
    EXPECT_NEAR(std::sin(2 * net.theta[c]), 2 * n.x * n.y, 1e-12);  // folding keeps 2 theta
  }
}

TEST(ContactNetwork, InvariantUnderTranslation) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto p = dense_random(seed);
    const auto before = keyed(p, packing::find_contacts(p));
    const core::Vec2 shift{0.37 * p.cell.h().xx + 1.3, -2.71 * p.cell.h().yy};
    for (std::size_t i = 0; i < p.particles.size(); ++i) {
      p.particles.set_position(i, p.particles.position(i) + shift);
    }
    expect_same_contacts(before, keyed(p, packing::find_contacts(p)), 1e-9);
    packing::wrap_positions(p);  // and after wrapping every centre into the box
    expect_same_contacts(before, keyed(p, packing::find_contacts(p)), 1e-9);
  }
}

TEST(ContactNetwork, RotatingTheSystemBy90DegreesRotatesEveryBranch) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto p = dense_random(seed);
    const auto before = keyed(p, packing::find_contacts(p));
    const core::Mat2 rot{0.0, -1.0, 1.0, 0.0};
    packing::Packing q = p;
    q.cell = core::Cell(rot * p.cell.h());
    for (std::size_t i = 0; i < p.particles.size(); ++i) {
      q.particles.set_position(i, rot * p.particles.position(i));
    }
    std::vector<Keyed> expected;
    for (auto [a, b, lx, ly] : before) expected.emplace_back(a, b, -ly, lx);
    std::sort(expected.begin(), expected.end());
    expect_same_contacts(expected, keyed(q, packing::find_contacts(q)), 1e-9);
  }
}

TEST(ContactNetwork, UpdateGeometryFollowsAnAffineStrain) {
  auto p = dense_random(5);
  ContactNetwork net = packing::find_contacts(p);
  const core::Mat2 e{1e-3, 2e-3, 0.0, -5e-4};
  const auto before = net;
  packing::apply_affine_strain(p, e);
  packing::update_geometry(net, p);
  for (std::size_t c = 0; c < net.size(); ++c) {
    const core::Vec2 expected = (core::Mat2::identity() + e) * before.branch(c);
    EXPECT_NEAR(net.lx[c], expected.x, 1e-12);
    EXPECT_NEAR(net.ly[c], expected.y, 1e-12);
  }
}

TEST(ContactNetwork, TwoDisksAcrossTheBoundary) {
  packing::Packing p;
  p.cell = core::Cell::rectangle(10.0, 10.0);
  p.particles.push_back(1, 0.5, 0.2, 5.0);
  p.particles.push_back(2, 0.6, 9.3, 5.0);
  const ContactNetwork net = packing::find_contacts(p);
  ASSERT_EQ(net.size(), 1u);
  EXPECT_NEAR(net.lx[0], -0.9, 1e-12);  // x_q - x_p across the boundary
  EXPECT_NEAR(net.overlap[0], 0.2, 1e-12);
  EXPECT_EQ(net.shift[0], (core::ImageShift{-1, 0}));
  EXPECT_NEAR(net.theta[0], 0.0, 1e-12);  // atan2 = pi folds to 0
}

// The contact rule (docs/formats.md, "Contacts"): the overlap computed from the stored centres
// must be strictly positive. Exactly touching disks (0.25 + 0.75 = 1 = 7.5 - 6.5 in doubles, also
// across the boundary) are no contact; two ulps of |l| more radius make one.
TEST(ContactNetwork, ExactTouchingIsNoContact) {
  for (double gap_x : {6.5, 0.125}) {  // inside the cell, and across its boundary
    packing::Packing p;
    p.cell = core::Cell::rectangle(8.0, 8.0);
    const double xq = gap_x == 6.5 ? 7.5 : 7.125;  // |l| = 1 exactly
    p.particles.push_back(1, 0.25, gap_x, 3.0);
    p.particles.push_back(2, 0.75, xq, 3.0);
    const packing::ContactNetwork touching = packing::find_contacts(p);
    EXPECT_EQ(packing::pair_overlap(0.25, 0.75, core::Vec2{1.0, 0.0}), 0.0);
    EXPECT_EQ(touching.size(), 0u) << "x_p " << gap_x;
    p.particles.radius[1] = 0.75 + 4e-16;  // the sum: 1 + 4.4e-16, two ulps of 1 above
    const packing::ContactNetwork pressed = packing::find_contacts(p);
    ASSERT_EQ(pressed.size(), 1u) << "x_p " << gap_x;
    EXPECT_GT(pressed.overlap[0], 0.0);
    EXPECT_TRUE(packing::in_contact(pressed.overlap[0]));
  }
}

namespace {

// Disks in a 16 x 16 square (whole cell vectors are exact doubles), moved far away by a
// translation: compensated (low parts), or rounded to plain doubles.
packing::Packing translated(const packing::Packing& p, core::Vec2 offset, bool compensated) {
  packing::Packing q = p;
  if (compensated) q.particles.add_low_parts();
  for (std::size_t i = 0; i < q.particles.size(); ++i) q.particles.displace(i, offset);
  return q;
}

packing::Packing square_packing(std::uint64_t seed) {
  packing::Packing p = test_support::random_overlapping_packing(seed, 300, 0.4, 0.9, 0.0);
  p.cell = core::Cell::rectangle(16.0, 16.0);
  packing::wrap_positions(p);
  return p;
}

}  // namespace

TEST(ContactNetwork, CompensatedCentresKeepTheBranchVectorsOfFarCoordinates) {
  // At |x| ~ 1e6 a double centre has ulp 1.2e-10: a plain translation there changes the branch
  // vectors by ~1e-10, the compensated one by nothing above the round-off of |l| ~ 1.
  const core::Vec2 offset{1e6 + 0.3, -1e6 + 0.7};
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const packing::Packing p = square_packing(seed);
    const auto before = keyed(p, packing::find_contacts(p));
    ASSERT_GT(before.size(), 50u);
    packing::Packing exact = translated(p, offset, true);
    ASSERT_TRUE(exact.particles.has_low_parts());
    expect_same_contacts(before, keyed(exact, packing::find_contacts(exact)), 1e-14);
    // wrapped back into the cell by whole cell vectors, still exact
    packing::wrap_positions(exact);
    for (std::size_t i = 0; i < exact.particles.size(); ++i) {
      ASSERT_GE(exact.particles.x[i], 0.0);
      ASSERT_LT(exact.particles.x[i], 16.0);
    }
    expect_same_contacts(before, keyed(exact, packing::find_contacts(exact)), 1e-14);

    const packing::Packing rounded = translated(p, offset, false);
    ASSERT_FALSE(rounded.particles.has_low_parts());
    const auto after = keyed(rounded, packing::find_contacts(rounded));
    ASSERT_EQ(after.size(), before.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < after.size(); ++k) {
      worst = std::max(worst, std::fabs(std::get<2>(after[k]) - std::get<2>(before[k])));
    }
    EXPECT_GT(worst, 1e-12);  // the test would not see a loss of digits otherwise
  }
}

TEST(ContactNetwork, AffineStrainDropsTheLowParts) {
  packing::Packing p = square_packing(1);
  p.particles.add_low_parts();
  packing::apply_affine_strain(p, core::Mat2::diag(1e-3, -1e-3));
  EXPECT_FALSE(p.particles.has_low_parts());
  p.particles.add_low_parts();
  p.particles.x_low.pop_back();
  EXPECT_THROW(packing::validate(p, "test"), InputError);
}
