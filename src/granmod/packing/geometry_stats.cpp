#include "granmod/packing/geometry_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granmod::packing {

std::vector<double> orientation_density(const std::vector<double>& theta, std::size_t bins) {
  std::vector<double> density(bins, 0.0);
  if (bins == 0 || theta.empty()) return density;
  const double width = std::numbers::pi / static_cast<double>(bins);
  for (double t : theta) {
    const auto b = std::min(bins - 1, static_cast<std::size_t>(t / width));
    density[b] += 1.0;
  }
  const double norm = 1.0 / (static_cast<double>(theta.size()) * width);
  for (double& d : density) d *= norm;
  return density;
}

GeometryStats geometry_stats(const Packing& packing, const ContactNetwork& net,
                             const RattlerMask& mask, std::size_t bins) {
  GeometryStats s;
  s.particles = packing.particles.size();
  s.contacts = net.size();
  s.rattlers = mask.rattlers;
  s.load_bearing_particles = mask.load_bearing_particles;
  s.load_bearing_contacts = mask.load_bearing_contacts;
  s.area = packing.cell.area();
  s.area_fraction = area_fraction(packing);
  s.mean_diameter = mean_diameter(packing.particles);
  const auto n = static_cast<double>(s.particles);
  const auto nlb = static_cast<double>(s.load_bearing_particles);
  s.coordination_all = n > 0 ? 2.0 * static_cast<double>(s.contacts) / n : 0.0;
  s.coordination_load_bearing =
      nlb > 0 ? 2.0 * static_cast<double>(s.load_bearing_contacts) / nlb : 0.0;
  s.number_density_load_bearing = nlb / s.area;

  double sum_l = 0.0, sum_l2 = 0.0;
  core::Mat2 fabric;
  std::vector<double> theta;
  theta.reserve(s.load_bearing_contacts);
  for (std::size_t c = 0; c < net.size(); ++c) {
    if (!mask.contact_kept[c]) continue;
    sum_l += net.length[c];
    sum_l2 += net.length[c] * net.length[c];
    const core::Vec2 nc = net.normal(c);
    fabric += core::outer(nc, nc);
    theta.push_back(net.theta[c]);
  }
  const auto nc = static_cast<double>(s.load_bearing_contacts);
  if (nc > 0) {
    const double d = s.mean_diameter;
    s.branch_mean_over_diameter = sum_l / nc / d;
    s.branch_sq_mean_over_diameter_sq = sum_l2 / nc / (d * d);
    s.fabric = (1.0 / nc) * fabric;
    const core::Mat2& f = s.fabric;
    s.fabric_anisotropy = std::sqrt((f.xx - f.yy) * (f.xx - f.yy) + 4.0 * f.xy * f.xy);
  }
  s.orientation_density = orientation_density(theta, bins);
  return s;
}

}  // namespace granmod::packing
