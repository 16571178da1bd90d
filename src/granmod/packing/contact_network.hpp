#pragma once
// The contact network of a packing (DESIGN.md section 2): p and q touch when
// R^p + R^q - |l| > 0, with l = x^q + h shift - x^p the minimum-image branch vector,
// n = l / |l|, t = (-n_y, n_x), theta = atan2(n_y, n_x) folded into [0, pi).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granmod/packing/particles.hpp"

namespace granmod::packing {

/// Contacts as a structure of arrays, ordered by (p, q) with p < q.
struct ContactNetwork {
  std::size_t num_particles = 0;
  std::vector<std::uint32_t> p, q;      // particle indices (positions in Particles)
  std::vector<core::ImageShift> shift;  // l = x_q + h shift - x_p
  std::vector<double> lx, ly;           // branch vector l (true length, overlap included)
  std::vector<double> length;           // |l|
  std::vector<double> overlap;          // R^p + R^q - |l|
  std::vector<double> theta;            // orientation folded into [0, pi)

  std::size_t size() const { return p.size(); }
  core::Vec2 branch(std::size_t c) const { return {lx[c], ly[c]}; }
  core::Vec2 normal(std::size_t c) const { return {lx[c] / length[c], ly[c] / length[c]}; }
  core::Vec2 tangent(std::size_t c) const { return core::perp(normal(c)); }
  void reserve(std::size_t n);
  /// Appends a contact between p and q (p < q) with branch vector l.
  void push_back(std::uint32_t pi, std::uint32_t qi, core::ImageShift s, core::Vec2 l,
                 double overlap_value);
};

/// Orientation of a branch vector folded into [0, pi).
double fold_orientation(core::Vec2 l);

/// The overlap R^p + R^q - |l| of a pair with branch vector l (from the stored centres).
inline double pair_overlap(double rp, double rq, core::Vec2 l) {
  return rp + rq - core::norm(l);
}

/// The contact rule of every layer (docs/formats.md, "Contacts"): a pair is in contact when its
/// overlap, computed from the stored centres, is strictly positive. Exact touching (overlap 0,
/// which a round trip through 17-digit files can produce) is no contact.
inline bool in_contact(double overlap) {
  return overlap > 0.0;
}

/// Finds every pair in contact (in_contact, O(N) cell list). Throws InputError if the cell is
/// narrower than twice the largest diameter.
ContactNetwork find_contacts(const Packing& packing);

/// Every pair with R^p + R^q - |l| > -gap (gap >= 0 widens the search, e.g. a Verlet skin); gap 0
/// is the contact rule.
ContactNetwork find_contacts(const Packing& packing, double gap);

/// The contacts c with keep_contact[c] != 0, in their original order.
ContactNetwork select_contacts(const ContactNetwork& net, const std::vector<std::uint8_t>& keep);

/// Recomputes the branch vectors of an existing network from current positions and cell, keeping
/// the pairs and image shifts (used after an affine deformation).
void update_geometry(ContactNetwork& net, const Packing& packing);

}  // namespace granmod::packing
