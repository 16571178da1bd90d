#pragma once
// Repeated rattler removal (DESIGN.md section 2): a particle with fewer than `min_contacts`
// contacts among the remaining particles is removed, and the rule is applied again until no
// particle changes. min_contacts = 2 when kt > 0 (the default rule), 3 when kt = 0.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmod/packing/contact_network.hpp"

namespace granmod::packing {

struct RattlerMask {
  std::vector<std::uint8_t> load_bearing;  // per particle: 1 if it carries load
  std::vector<std::uint8_t> contact_kept;  // per contact: 1 if both ends are load-bearing
  std::size_t rattlers = 0;
  std::size_t load_bearing_particles = 0;
  std::size_t load_bearing_contacts = 0;
};

RattlerMask remove_rattlers(const ContactNetwork& net, int min_contacts = 2);

/// The network of load-bearing contacts only (indices still refer to the full particle set).
ContactNetwork load_bearing_network(const ContactNetwork& net, const RattlerMask& mask);

}  // namespace granmod::packing
