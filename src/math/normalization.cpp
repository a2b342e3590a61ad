#include "fieldray/math/normalization.h"

#include <algorithm>
#include <stdexcept>

namespace fieldray {

Normalization Normalization::transfer(const std::vector<std::pair<double, double>>& knots) {
  if (knots.size() < 2) throw std::logic_error("a transfer function needs two knots");
  Normalization n;
  for (const auto& [v, rho] : knots) {
    if (!n.knotValue.empty() && !(v > n.knotValue.back()))
      throw std::logic_error("transfer knots must increase");
    n.knotValue.push_back(v);
    n.knotDensity.push_back(rho);
  }
  n.lo = n.knotValue.front();
  n.hiValue = n.knotValue.back();
  n.invSpan = 1 / (n.hiValue - n.lo);
  return n;
}

double Normalization::transferDensity(double v) const {
  if (!(v > knotValue.front())) return v != v ? 0 : knotDensity.front();  // NaN reads as 0
  if (!(v < knotValue.back())) return knotDensity.back();
  const std::size_t k =
      std::size_t(std::upper_bound(knotValue.begin(), knotValue.end(), v) - knotValue.begin() - 1);
  const double f = (v - knotValue[k]) / (knotValue[k + 1] - knotValue[k]);
  return knotDensity[k] + f * (knotDensity[k + 1] - knotDensity[k]);
}

double Normalization::transferSlope(double v) const {
  if (!(v > knotValue.front()) || !(v < knotValue.back())) return 0;
  const std::size_t k =
      std::size_t(std::upper_bound(knotValue.begin(), knotValue.end(), v) - knotValue.begin() - 1);
  return (knotDensity[k + 1] - knotDensity[k]) / (knotValue[k + 1] - knotValue[k]);
}

}  // namespace fieldray
