// A nonnegative real number with a double mantissa and a separate 64-bit binary exponent.
//
// The harmonic field u = 1 - phi of a Dirichlet problem decays like exp(-a d) along a corridor
// (a = acosh(2 - cos(pi / (w + 1))) for width w, see docs/planner.md); it leaves the range of a
// double (about 2^-1074) some 225 (w + 1) cells from the goal. Every quantity the planner's
// triangular solves produce is a sum of nonnegative terms (the Laplace matrix is a Stieltjes
// M-matrix, so L^{-1} >= 0), so a value m 2^e with m in [1, 2) and e an int64 carries the
// field without cancellation over any range a grid can produce (|e| up to 2^62).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hfgrid {

struct Wide {
  double m = 0.0;      ///< mantissa: 0, or in [1, 2)
  std::int64_t e = 0;  ///< binary exponent: the value is m 2^e

  static constexpr double kLn2 = 0.69314718055994530942;

  /// A nonnegative finite double as a Wide (0 for 0).
  static Wide from_double(double x) {
    if (!(x > 0.0)) return {};
    if (x >= std::numeric_limits<double>::min() && x <= std::numeric_limits<double>::max()) {
      // a normal double: its exponent and mantissa from its bits (IEEE 754 binary64)
      const auto bits = std::bit_cast<std::uint64_t>(x);
      constexpr std::uint64_t kExponentBits = std::uint64_t{0x7ff} << 52;
      return {std::bit_cast<double>((bits & ~kExponentBits) | (std::uint64_t{1023} << 52)),
              static_cast<std::int64_t>((bits & kExponentBits) >> 52) - 1023};
    }
    int ex = 0;                            // subnormal (or inf)
    const double mm = std::frexp(x, &ex);  // mm in [0.5, 1)
    return {mm * 2.0, static_cast<std::int64_t>(ex) - 1};
  }
  /// exp(log_value) as a Wide; -inf gives 0.
  static Wide from_log(double log_value) {
    if (!(log_value > -std::numeric_limits<double>::infinity())) return {};
    const double l2 = log_value / kLn2;
    const double fl = std::floor(l2);
    Wide w{std::exp2(l2 - fl), static_cast<std::int64_t>(fl)};
    if (w.m >= 2.0) {
      w.m *= 0.5;
      ++w.e;
    }
    return w;
  }

  bool is_zero() const { return m == 0.0; }
  /// The natural logarithm; -inf for 0.
  double log() const {
    return m > 0.0 ? std::log(m) + static_cast<double>(e) * kLn2 : -std::numeric_limits<double>::infinity();
  }
  /// The value as a double (0 on underflow, inf on overflow).
  double to_double() const {
    if (m == 0.0) return 0.0;
    if (e > 1100) return std::numeric_limits<double>::infinity();
    if (e < -1100) return 0.0;
    return std::ldexp(m, static_cast<int>(e));
  }
  /// The value times 2^-shift as a double (for local rescaling: shift = the largest exponent).
  double scaled(std::int64_t shift) const {
    if (m == 0.0) return 0.0;
    const std::int64_t d = e - shift;
    if (d >= -1022 && d <= 1022)  // 2^d built from its bits (the common case: a local rescale)
      return m * std::bit_cast<double>(static_cast<std::uint64_t>(d + 1023) << 52);
    if (d < -1100) return 0.0;
    if (d > 1100) return std::numeric_limits<double>::infinity();
    return std::ldexp(m, static_cast<int>(d));
  }
};

namespace wide_detail {

/// 2^k for an integer k in [-1022, 1023] (0 for k = -1023), built from its bits.
inline double pow2(std::int64_t k) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
}

/// v 2^e renormalised to m in [1, 2); v must be a positive finite double.
inline Wide normalize(double v, std::int64_t e) {
  if (v >= std::numeric_limits<double>::min()) {
    std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    const auto ex = static_cast<std::int64_t>((bits >> 52) & 0x7ff) - 1023;
    bits = (bits & ~(std::uint64_t{0x7ff} << 52)) | (std::uint64_t{1023} << 52);
    return {std::bit_cast<double>(bits), e + ex};
  }
  Wide w = Wide::from_double(v);  // subnormal
  w.e += e;
  return w;
}

}  // namespace wide_detail

/// acc += c x for c >= 0 (no cancellation can occur: both terms are nonnegative).
inline void add_scaled(Wide& acc, double c, const Wide& x) {
  const double t = c * x.m;
  if (!(t > 0.0)) return;
  if (acc.m == 0.0) {
    acc = wide_detail::normalize(t, x.e);
    return;
  }
  const std::int64_t d = x.e - acc.e;
  if (d <= 0) {
    if (d < -1000) return;  // below 2^-1000 of acc: beyond double resolution
    acc = wide_detail::normalize(acc.m + t * wide_detail::pow2(d), acc.e);
  } else {
    if (d > 1000) {
      acc = wide_detail::normalize(t, x.e);
      return;
    }
    acc = wide_detail::normalize(t + acc.m * wide_detail::pow2(-d), x.e);
  }
}

/// a + b for nonnegative a, b.
inline Wide operator+(Wide a, const Wide& b) {
  add_scaled(a, 1.0, b);
  return a;
}

/// x times a positive finite double c.
inline Wide operator*(const Wide& x, double c) {
  if (x.m == 0.0 || !(c > 0.0)) return {};
  return wide_detail::normalize(x.m * c, x.e);
}

/// Exact ordering of nonnegative Wide values.
inline bool operator<(const Wide& a, const Wide& b) {
  if (a.m == 0.0 || b.m == 0.0) return a.m == 0.0 && b.m != 0.0;
  return a.e != b.e ? a.e < b.e : a.m < b.m;
}
inline bool operator==(const Wide& a, const Wide& b) { return a.m == b.m && (a.m == 0.0 || a.e == b.e); }
inline bool operator>(const Wide& a, const Wide& b) { return b < a; }

/// a / b as a double (both > 0; 0 or inf when the ratio leaves the double range).
inline double ratio(const Wide& a, const Wide& b) {
  if (a.m == 0.0) return 0.0;
  if (b.m == 0.0) return std::numeric_limits<double>::infinity();
  const std::int64_t d = a.e - b.e;
  if (d < -1100) return 0.0;
  if (d > 1100) return std::numeric_limits<double>::infinity();
  return std::ldexp(a.m / b.m, static_cast<int>(d));
}

}  // namespace hfgrid
