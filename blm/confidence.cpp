#include "blm/confidence.hpp"

#include "blm/input_error.hpp"

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <string>

namespace flexgrip::blm {

double z_score(double level, ConfidenceMode mode, int n_constraints) {
  if (!(level > 0.0 && level < 1.0)) throw InputError("confidence.level", number(level), "must lie strictly between 0 and 1");
  if (n_constraints < 1) throw InputError("confidence constraints", std::to_string(n_constraints), "must be >= 1");
  const double p = mode == ConfidenceMode::joint ? 1.0 - (1.0 - level) / n_constraints : level;
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace flexgrip::blm
