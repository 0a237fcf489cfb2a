#include "haptics/device_spec.hpp"

#include <cmath>

namespace hysim::haptics {

double passivity_stiffness_limit(double device_damping_n_s_per_m, double period_s) {
  // Invalid inputs give no admissible stiffness at all, which fails safe.
  if (!(period_s > 0.0) || !(device_damping_n_s_per_m >= 0.0) || !std::isfinite(period_s) ||
      !std::isfinite(device_damping_n_s_per_m))
    return 0.0;
  return 2.0 * device_damping_n_s_per_m / period_s;
}

}  // namespace hysim::haptics
