#include "granmod/packing/stress.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace granmod::packing {

StressSum love_weber_stress(double area, const ContactNetwork& net, std::span<const double> fx,
                            std::span<const double> fy) {
  core::Mat2 sum;
  for (std::size_t c = 0; c < net.size(); ++c) sum += core::outer({fx[c], fy[c]}, net.branch(c));
  StressSum out;
  out.raw = (1.0 / area) * sum;
  out.sigma = out.raw.sym();
  const core::Mat2& s = out.sigma;
  const double frob = std::sqrt(s.xx * s.xx + 2.0 * s.xy * s.xy + s.yy * s.yy);
  out.asymmetry = frob > 0.0 ? 0.5 * std::abs(out.raw.xy - out.raw.yx) / frob : 0.0;
  return out;
}

StressSum overlap_stress(double area, const ContactNetwork& net, double kn) {
  std::vector<double> fx(net.size()), fy(net.size());
  for (std::size_t c = 0; c < net.size(); ++c) {
    const core::Vec2 f = -(kn * net.overlap[c]) * net.normal(c);
    fx[c] = f.x;
    fy[c] = f.y;
  }
  return love_weber_stress(area, net, fx, fy);
}

std::vector<core::Vec2> overlap_net_forces(const ContactNetwork& net, double kn) {
  std::vector<core::Vec2> sum(net.num_particles);
  for (std::size_t c = 0; c < net.size(); ++c) {
    const core::Vec2 f = (kn * net.overlap[c]) * net.normal(c);
    sum[net.p[c]] -= f;
    sum[net.q[c]] += f;
  }
  return sum;
}

double overlap_force_imbalance(const ContactNetwork& net) {
  double mean = 0.0;
  for (std::size_t c = 0; c < net.size(); ++c) mean += std::abs(net.overlap[c]);
  if (!(mean > 0.0)) return 0.0;
  mean /= static_cast<double>(net.size());
  double worst = 0.0;
  for (const core::Vec2& f : overlap_net_forces(net, 1.0)) worst = std::max(worst, core::norm(f));
  return worst / mean;
}

}  // namespace granmod::packing
