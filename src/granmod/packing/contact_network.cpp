#include "granmod/packing/contact_network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "granmod/packing/cell_list.hpp"

namespace granmod::packing {

void ContactNetwork::reserve(std::size_t n) {
  p.reserve(n);
  q.reserve(n);
  shift.reserve(n);
  lx.reserve(n);
  ly.reserve(n);
  length.reserve(n);
  overlap.reserve(n);
  theta.reserve(n);
}

void ContactNetwork::push_back(std::uint32_t pi, std::uint32_t qi, core::ImageShift s, core::Vec2 l,
                               double overlap_value) {
  p.push_back(pi);
  q.push_back(qi);
  shift.push_back(s);
  lx.push_back(l.x);
  ly.push_back(l.y);
  length.push_back(core::norm(l));
  overlap.push_back(overlap_value);
  theta.push_back(fold_orientation(l));
}

double fold_orientation(core::Vec2 l) {
  double t = std::atan2(l.y, l.x);
  if (t < 0.0) t += std::numbers::pi;
  if (t >= std::numbers::pi) t -= std::numbers::pi;
  return t;
}

namespace {

struct RawPair {
  std::uint32_t p, q;
  core::ImageShift shift;
  core::Vec2 l;
};

}  // namespace

ContactNetwork find_contacts(const Packing& packing) {
  return find_contacts(packing, 0.0);
}

ContactNetwork find_contacts(const Packing& packing, double gap) {
  const Particles& parts = packing.particles;
  const double* radius = parts.radius.data();
  std::vector<RawPair> raw;
  raw.reserve(3 * parts.size());
  // The candidates of a slightly wider search (the cell list works on wrapped copies of the
  // centres, whose differences can differ from l in the last bits, more so far from the
  // origin), decided on the branch vectors of the stored centres (exact with compensated
  // centres).
  double reach = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    reach = std::max({reach, std::fabs(parts.x[i]), std::fabs(parts.y[i])});
  }
  const double margin =
      1e-9 * (1.0 + max_radius(parts)) + 8.0 * std::numeric_limits<double>::epsilon() * reach;
  const CellList cells(packing.cell, parts.x, parts.y, parts.radius, gap + margin);
  cells.for_each_pair([&](std::uint32_t i, std::uint32_t j, core::Vec2, core::ImageShift s) {
    const core::Vec2 l = branch_vector(packing, i, j, s);
    const double overlap = pair_overlap(radius[i], radius[j], l);
    if (gap > 0.0 ? overlap > -gap : in_contact(overlap)) raw.push_back({i, j, s, l});
  });

  // Candidates come in bin order; a counting sort by p, then by q within each p, gives the
  // canonical (p, q) order whatever the input order of the particles in space.
  const std::size_t n = parts.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const RawPair& r : raw) ++start[r.p + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> order(raw.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t k = 0; k < raw.size(); ++k) order[fill[raw[k].p]++] = k;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (start[i + 1] - start[i] < 2) continue;
    std::sort(order.begin() + start[i], order.begin() + start[i + 1],
              [&](std::uint32_t a, std::uint32_t b) { return raw[a].q < raw[b].q; });
  }

  ContactNetwork net;
  net.num_particles = n;
  const std::size_t nc = raw.size();
  net.p.resize(nc);
  net.q.resize(nc);
  net.shift.resize(nc);
  net.lx.resize(nc);
  net.ly.resize(nc);
  net.length.resize(nc);
  net.overlap.resize(nc);
  net.theta.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const RawPair& r = raw[order[c]];
    const double len = core::norm(r.l);
    net.p[c] = r.p;
    net.q[c] = r.q;
    net.shift[c] = r.shift;
    net.lx[c] = r.l.x;
    net.ly[c] = r.l.y;
    net.length[c] = len;
    net.overlap[c] = pair_overlap(radius[r.p], radius[r.q], r.l);
    net.theta[c] = fold_orientation(r.l);
  }
  return net;
}

ContactNetwork select_contacts(const ContactNetwork& net, const std::vector<std::uint8_t>& keep) {
  ContactNetwork out;
  out.num_particles = net.num_particles;
  for (std::size_t c = 0; c < net.size(); ++c) {
    if (!keep[c]) continue;
    out.p.push_back(net.p[c]);
    out.q.push_back(net.q[c]);
    out.shift.push_back(net.shift[c]);
    out.lx.push_back(net.lx[c]);
    out.ly.push_back(net.ly[c]);
    out.length.push_back(net.length[c]);
    out.overlap.push_back(net.overlap[c]);
    out.theta.push_back(net.theta[c]);
  }
  return out;
}

void update_geometry(ContactNetwork& net, const Packing& packing) {
  const Particles& parts = packing.particles;
  for (std::size_t c = 0; c < net.size(); ++c) {
    const auto i = net.p[c], j = net.q[c];
    const core::Vec2 l = branch_vector(packing, i, j, net.shift[c]);
    net.lx[c] = l.x;
    net.ly[c] = l.y;
    net.length[c] = core::norm(l);
    net.overlap[c] = pair_overlap(parts.radius[i], parts.radius[j], l);
    net.theta[c] = fold_orientation(l);
  }
}

}  // namespace granmod::packing
