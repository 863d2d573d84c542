#include "hfgrid/core/colormap.h"

#include <algorithm>
#include <cmath>

namespace hfgrid {

std::array<double, 3> viridis(double t) {
  // Degree-6 minimax fit by Matt Zucker (shadertoy.com/view/WlfXRN, CC0), Horner form, to the
  // viridis table of BIDS/colormap colormaps.py. Row k holds the coefficient of t^k for R, G, B.
  static constexpr double c[7][3] = {
      {0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
      {0.1050930431085774, 1.404613529898575, 1.384590162594685},
      {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
      {-4.634230498983486, -5.799100973351585, -19.33244095627987},
      {6.228269936347081, 14.17993336680509, 56.69055260068105},
      {4.776384997670288, -13.74514537774601, -65.35303263337234},
      {-5.435455855934631, 4.645852612178535, 26.3124352495832},
  };
  if (!(t >= 0)) t = 0;  // also NaN
  t = std::min(t, 1.0);
  std::array<double, 3> rgb{};
  for (int ch = 0; ch < 3; ++ch) {
    double v = c[6][ch];
    for (int k = 5; k >= 0; --k) v = c[k][ch] + t * v;
    rgb[static_cast<std::size_t>(ch)] = std::clamp(v, 0.0, 1.0);
  }
  return rgb;
}

std::array<std::uint8_t, 3> viridis_rgb8(double t) {
  struct Lut {
    std::array<std::array<std::uint8_t, 3>, 256> rgb{};
    Lut() {
      for (int i = 0; i < 256; ++i) {
        const auto v = viridis(i / 255.0);
        for (std::size_t ch = 0; ch < 3; ++ch)
          rgb[static_cast<std::size_t>(i)][ch] = static_cast<std::uint8_t>(std::lround(v[ch] * 255.0));
      }
    }
  };
  static const Lut lut;
  if (!(t >= 0)) t = 0;
  t = std::min(t, 1.0);
  return lut.rgb[static_cast<std::size_t>(std::lround(t * 255.0))];
}

}  // namespace hfgrid
