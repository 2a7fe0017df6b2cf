#include "fiber/fiber_stats.h"

#include <cmath>
#include <limits>
#include <vector>

namespace tubule {

double measured_persistence_length_um(const FiberNetwork& network, double step_nm) {
  std::vector<double> sum;            // sum of t(s) . t(s + k step) over pairs, by k
  std::vector<std::size_t> pairs;
  for (const Fiber& f : network.fibers) {
    const auto n = static_cast<std::size_t>(f.length_nm() / step_nm) + 1;
    if (n < 2) continue;
    std::vector<Vec3> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = f.sample(std::min(f.length_nm(), static_cast<double>(i) * step_nm)).tangent;
    if (sum.size() < n) {
      sum.resize(n, 0.0);
      pairs.resize(n, 0);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 1; i + k < n; ++k) {
        sum[k] += glm::dot(t[i], t[i + k]);
        ++pairs[k];
      }
  }
  // Least squares through the origin of y = -ln<cos> against d: Lp = sum d^2 / sum d y.
  double dd = 0.0, dy = 0.0;
  for (std::size_t k = 1; k < sum.size(); ++k) {
    if (pairs[k] < 100) break;
    double c = sum[k] / static_cast<double>(pairs[k]);
    if (c < 0.3) break;
    double d_um = static_cast<double>(k) * step_nm / 1000.0;
    dd += d_um * d_um;
    dy += d_um * -std::log(c);
  }
  if (dd == 0.0) return 0.0;
  return dy > 0.0 ? dd / dy : std::numeric_limits<double>::infinity();
}

}  // namespace tubule
