#include "granmod/packing/rattlers.hpp"

#include <numeric>

#include "granmod/packing/adjacency.hpp"

namespace granmod::packing {

RattlerMask remove_rattlers(const ContactNetwork& net, int min_contacts) {
  const std::size_t n = net.num_particles;
  const std::size_t nc = net.size();
  RattlerMask mask;
  mask.load_bearing.assign(n, 1);
  mask.contact_kept.assign(nc, 1);

  // Removing a particle can only lower its neighbours' counts, so a worklist examines each
  // particle O(degree) times.
  const Adjacency adjacency(net);
  std::vector<int> degree(n, 0);
  for (std::size_t i = 0; i < n; ++i) degree[i] = static_cast<int>(adjacency.degree(i));
  std::vector<std::uint32_t> work;
  for (std::size_t i = 0; i < n; ++i) {
    if (degree[i] < min_contacts) work.push_back(static_cast<std::uint32_t>(i));
  }
  while (!work.empty()) {
    const std::uint32_t i = work.back();
    work.pop_back();
    if (!mask.load_bearing[i]) continue;
    mask.load_bearing[i] = 0;
    for (const std::uint32_t c : adjacency.contacts_of(i)) {
      if (!mask.contact_kept[c]) continue;
      mask.contact_kept[c] = 0;
      const std::uint32_t other = other_end(net, c, i);
      --degree[other];
      --degree[i];
      if (mask.load_bearing[other] && degree[other] < min_contacts) work.push_back(other);
    }
  }
  mask.load_bearing_particles = static_cast<std::size_t>(
      std::accumulate(mask.load_bearing.begin(), mask.load_bearing.end(), 0L));
  mask.rattlers = n - mask.load_bearing_particles;
  mask.load_bearing_contacts = static_cast<std::size_t>(
      std::accumulate(mask.contact_kept.begin(), mask.contact_kept.end(), 0L));
  return mask;
}

ContactNetwork load_bearing_network(const ContactNetwork& net, const RattlerMask& mask) {
  return select_contacts(net, mask.contact_kept);
}

}  // namespace granmod::packing
