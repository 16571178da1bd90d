#include "granmod/packing/adjacency.hpp"

namespace granmod::packing {

Adjacency::Adjacency(const ContactNetwork& net) : start_(net.num_particles + 1, 0) {
  for (std::size_t c = 0; c < net.size(); ++c) {
    ++start_[net.p[c] + 1];
    ++start_[net.q[c] + 1];
  }
  for (std::size_t i = 0; i < net.num_particles; ++i) start_[i + 1] += start_[i];
  contact_.resize(start_.back());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t c = 0; c < net.size(); ++c) {
    contact_[fill[net.p[c]]++] = static_cast<std::uint32_t>(c);
    contact_[fill[net.q[c]]++] = static_cast<std::uint32_t>(c);
  }
}

}  // namespace granmod::packing
