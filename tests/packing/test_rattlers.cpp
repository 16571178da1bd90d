#include <gtest/gtest.h>

#include "granmod/packing/rattlers.hpp"

using namespace granmod::packing;

namespace {

ContactNetwork network_of(std::size_t n, std::vector<std::pair<std::uint32_t, std::uint32_t>> e) {
  ContactNetwork net;
  net.num_particles = n;
  for (auto [a, b] : e) net.push_back(a, b, {}, {1.0, 0.0}, 0.0);
  return net;
}

}  // namespace

TEST(Rattlers, ChainsArePeeledRepeatedly) {
  // Triangle 0-1-2 with a dangling chain 2-3-4 and an isolated particle 5.
  const auto net = network_of(6, {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}});
  const auto mask = remove_rattlers(net, 2);
  EXPECT_EQ(mask.rattlers, 3u);  // 4 (1 contact), then 3, and 5 (none)
  EXPECT_EQ(mask.load_bearing, (std::vector<std::uint8_t>{1, 1, 1, 0, 0, 0}));
  EXPECT_EQ(mask.load_bearing_contacts, 3u);
  EXPECT_EQ(load_bearing_network(net, mask).size(), 3u);
}

TEST(Rattlers, FrictionlessRuleNeedsThreeContacts) {
  // A triangle: every particle has 2 contacts, fine with kt > 0, all rattlers with kt = 0.
  const auto net = network_of(3, {{0, 1}, {1, 2}, {0, 2}});
  EXPECT_EQ(remove_rattlers(net, 2).rattlers, 0u);
  EXPECT_EQ(remove_rattlers(net, 3).rattlers, 3u);
  // K4 (each has 3 contacts) survives the kt = 0 rule.
  const auto k4 = network_of(4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}});
  EXPECT_EQ(remove_rattlers(k4, 3).rattlers, 0u);
}
