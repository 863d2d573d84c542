// Robot arms: forward kinematics and input parsing (arm/model.h).
#include "hfgrid/arm/model.h"

#include <cmath>
#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid {

JointRange JointRange::limited(double lo_rad, double hi_rad) {
  if (!(std::isfinite(lo_rad) && std::isfinite(hi_rad) && lo_rad < hi_rad))
    throw InputError("joint range " + std::to_string(lo_rad) + ":" + std::to_string(hi_rad) +
                     ": needs finite LO < HI (radians)");
  if (hi_rad - lo_rad > 2 * kPi + 1e-12)
    throw InputError("joint range " + std::to_string(lo_rad) + ":" + std::to_string(hi_rad) +
                     ": wider than a full turn (use `full` for a joint without limits)");
  if (lo_rad < -2 * kPi || hi_rad > 2 * kPi)
    throw InputError("joint range " + std::to_string(lo_rad) + ":" + std::to_string(hi_rad) +
                     ": must lie within [-2 pi, 2 pi]");
  JointRange r;
  r.full = false;
  r.lo_rad = lo_rad;
  r.hi_rad = hi_rad;
  return r;
}

bool JointRange::contains(double q_rad) const {
  if (!std::isfinite(q_rad)) return false;
  if (full) return true;
  return q_rad >= lo_rad && q_rad <= hi_rad;
}

double wrap_angle(double q_rad) {
  if (q_rad >= -kPi && q_rad < kPi) return q_rad;
  double w = std::fmod(q_rad + kPi, 2 * kPi);
  if (w < 0) w += 2 * kPi;
  w -= kPi;
  if (w >= kPi) w -= 2 * kPi;  // rounding at the top end
  return w;
}

void PlanarArm::validate() const {
  const int n = dof();
  if (n != 2 && n != 3) throw InputError("--links: a planar arm has 2 or 3 links, got " + std::to_string(n));
  for (int i = 0; i < n; ++i)
    if (!(std::isfinite(lengths_m[static_cast<std::size_t>(i)]) &&
          lengths_m[static_cast<std::size_t>(i)] > 0))
      throw InputError("--links: link " + std::to_string(i + 1) + " needs a positive finite length (metres)");
  if (static_cast<int>(widths_m.size()) != n)
    throw InputError("--widths: needs one width per link (" + std::to_string(n) + "), got " +
                     std::to_string(widths_m.size()));
  for (int i = 0; i < n; ++i)
    if (!(std::isfinite(widths_m[static_cast<std::size_t>(i)]) && widths_m[static_cast<std::size_t>(i)] >= 0))
      throw InputError("--widths: link " + std::to_string(i + 1) + " needs a finite width >= 0 (metres)");
  if (static_cast<int>(joints.size()) != n)
    throw InputError("--limits: needs one range per joint (" + std::to_string(n) + ")");
  if (!(std::isfinite(base_m[0]) && std::isfinite(base_m[1]))) throw InputError("--base: must be finite");
}

std::vector<std::array<double, 2>> PlanarArm::joint_positions(const std::vector<double>& q_rad) const {
  // p_i = p_{i-1} + L_i (cos a_i, sin a_i), a_i = q_1 + ... + q_i (Craig §3.6).
  std::vector<std::array<double, 2>> p{base_m};
  double a = 0.0;
  for (std::size_t i = 0; i < lengths_m.size(); ++i) {
    a += q_rad.at(i);
    const auto& b = p.back();
    p.push_back({b[0] + lengths_m[i] * std::cos(a), b[1] + lengths_m[i] * std::sin(a)});
  }
  return p;
}

std::array<double, 2> PlanarArm::end_effector(const std::vector<double>& q_rad) const {
  return joint_positions(q_rad).back();
}

void SpatialArm::validate() const {
  if (!(std::isfinite(column_m) && column_m >= 0))
    throw InputError("--links: the column height needs to be >= 0 (metres)");
  for (int i = 0; i < 2; ++i)
    if (!(std::isfinite(lengths_m[static_cast<std::size_t>(i)]) &&
          lengths_m[static_cast<std::size_t>(i)] > 0))
      throw InputError("--links: link " + std::to_string(i + 2) + " needs a positive finite length (metres)");
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(widths_m[static_cast<std::size_t>(i)]) && widths_m[static_cast<std::size_t>(i)] >= 0))
      throw InputError("--widths: link " + std::to_string(i + 1) + " needs a finite width >= 0 (metres)");
  for (double b : base_m)
    if (!std::isfinite(b)) throw InputError("--base: must be finite");
}

std::array<std::array<double, 3>, 4> SpatialArm::joint_positions(const std::array<double, 3>& q) const {
  // Spong, Hutchinson & Vidyasagar §3.3.1 (elbow manipulator), see arm/model.h.
  const std::array<double, 3> s{base_m[0], base_m[1], base_m[2] + column_m};
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  const std::array<double, 3> e{s[0] + lengths_m[0] * c2 * c1, s[1] + lengths_m[0] * c2 * s1,
                                s[2] + lengths_m[0] * s2};
  const std::array<double, 3> w{e[0] + lengths_m[1] * c23 * c1, e[1] + lengths_m[1] * c23 * s1,
                                e[2] + lengths_m[1] * s23};
  return {base_m, s, e, w};
}

std::array<double, 3> SpatialArm::end_effector(const std::array<double, 3>& q_rad) const {
  return joint_positions(q_rad)[3];
}

std::vector<JointRange> parse_joint_ranges(const std::string& text, int joints, const std::string& what) {
  std::vector<JointRange> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "full") {
      out.push_back(JointRange::full_rotation());
      continue;
    }
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw InputError(what + ": '" + item + "' is neither `full` nor LO:HI (radians)");
    const auto lo = parse_number_list(item.substr(0, colon), what);
    const auto hi = parse_number_list(item.substr(colon + 1), what);
    if (lo.size() != 1 || hi.size() != 1) throw InputError(what + ": '" + item + "' is not LO:HI");
    try {
      out.push_back(JointRange::limited(lo[0], hi[0]));
    } catch (const InputError& e) {
      throw InputError(what + ": " + e.what());
    }
  }
  if (static_cast<int>(out.size()) != joints)
    throw InputError(what + ": needs " + std::to_string(joints) + " ranges (one per joint), got " +
                     std::to_string(out.size()));
  return out;
}

}  // namespace hfgrid
