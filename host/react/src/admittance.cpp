#include "hfgrid/react/admittance.h"

#include <cmath>

#include "hfgrid/core/error.h"

namespace hfgrid {

void admittance_nd(std::span<const double> a, std::span<const double> w, std::span<double> out) {
  if (a.size() != w.size() || a.size() != out.size())
    throw InputError("admittance_nd: vectors of different sizes");
  double aa = 0.0, aw = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    aa += a[i] * a[i];
    aw += a[i] * w[i];
  }
  // (|a|^2 I - a a^T) w = |a|^2 w - <a, w> a (eq. 15 by the vector triple product).
  for (std::size_t i = 0; i < a.size(); ++i) out[i] = aa * w[i] - aw * a[i];
}

namespace {
std::array<double, 3> cross(const std::array<double, 3>& x, const std::array<double, 3>& y) {
  return {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
}
}  // namespace

std::array<double, 3> admittance_cross3(const std::array<double, 3>& a, const std::array<double, 3>& w) {
  const auto inner = cross(a, w);
  const auto outer = cross(a, inner);
  return {-outer[0], -outer[1], -outer[2]};  // eq. (15): A w = -(grad phi x (grad phi x w))
}

std::vector<double> admittance_velocity(std::span<const double> g, std::span<const double> w, double eps_eq) {
  if (g.size() != w.size()) throw InputError("admittance_velocity: vectors of different sizes");
  std::vector<double> v(g.begin(), g.end());
  double gw = 0.0, ww = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    gw += g[i] * w[i];
    ww += w[i] * w[i];
  }
  if (ww == 0.0) return v;
  std::vector<double> t(g.size());
  admittance_nd(g, w, t);                             // |g| = 1: (I - g g^T) w
  const double k_eq = 1.0 / (eps_eq + std::abs(gw));  // eq. (12) with the unit direction g
  for (std::size_t i = 0; i < g.size(); ++i) v[i] += k_eq * t[i];
  return v;
}

}  // namespace hfgrid
