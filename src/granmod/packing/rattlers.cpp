#include "granmod/packing/rattlers.hpp"

#include <numeric>

namespace granmod::packing {

RattlerMask remove_rattlers(const ContactNetwork& net, int min_contacts) {
  const std::size_t n = net.num_particles;
  const std::size_t nc = net.size();
  RattlerMask mask;
  mask.load_bearing.assign(n, 1);
  mask.contact_kept.assign(nc, 1);

  // Adjacency in CSR form, then a worklist: removing a particle can only lower its neighbours'
  // counts, so each particle is examined O(degree) times.
  std::vector<int> degree(n, 0);
  for (std::size_t c = 0; c < nc; ++c) {
    ++degree[net.p[c]];
    ++degree[net.q[c]];
  }
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) start[i + 1] = start[i] + static_cast<std::size_t>(degree[i]);
  std::vector<std::uint32_t> adj_contact(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t c = 0; c < nc; ++c) {
    adj_contact[fill[net.p[c]]++] = static_cast<std::uint32_t>(c);
    adj_contact[fill[net.q[c]]++] = static_cast<std::uint32_t>(c);
  }
  std::vector<std::uint32_t> work;
  for (std::size_t i = 0; i < n; ++i) {
    if (degree[i] < min_contacts) work.push_back(static_cast<std::uint32_t>(i));
  }
  while (!work.empty()) {
    const std::uint32_t i = work.back();
    work.pop_back();
    if (!mask.load_bearing[i]) continue;
    mask.load_bearing[i] = 0;
    for (std::size_t k = start[i]; k < start[i + 1]; ++k) {
      const std::uint32_t c = adj_contact[k];
      if (!mask.contact_kept[c]) continue;
      mask.contact_kept[c] = 0;
      const std::uint32_t other = net.p[c] == i ? net.q[c] : net.p[c];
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
