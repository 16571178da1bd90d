#pragma once
// Particle -> contacts adjacency of a contact network in compressed (CSR) form.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granmod/packing/contact_network.hpp"

namespace granmod::packing {

class Adjacency {
 public:
  explicit Adjacency(const ContactNetwork& net);
  /// Indices of the contacts of particle i, in increasing order.
  std::span<const std::uint32_t> contacts_of(std::size_t i) const {
    return {contact_.data() + start_[i], start_[i + 1] - start_[i]};
  }
  std::size_t degree(std::size_t i) const { return start_[i + 1] - start_[i]; }
  std::size_t num_particles() const { return start_.size() - 1; }

 private:
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> contact_;
};

/// The other particle of contact c seen from particle i.
inline std::uint32_t other_end(const ContactNetwork& net, std::size_t c, std::size_t i) {
  return net.p[c] == i ? net.q[c] : net.p[c];
}

}  // namespace granmod::packing
