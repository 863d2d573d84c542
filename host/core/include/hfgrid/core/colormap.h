// The viridis colour map (van der Walt & Smith, matplotlib 2.0, BIDS/colormap, CC0): perceptually
// uniform and readable in grey and by colour-blind viewers.
//
// Computed from the degree-6 minimax polynomial fit of Matt Zucker, "fitting polynomials to
// matplotlib colormaps" (shadertoy.com/view/WlfXRN, CC0) to the 256-entry table of
// BIDS/colormap colormaps.py; its maximum error is about 0.01 per channel.
#pragma once

#include <array>
#include <cstdint>

namespace hfgrid {

/// viridis(t) for t in [0, 1] (clamped), each channel in [0, 1].
std::array<double, 3> viridis(double t);
/// viridis(t) as 8-bit RGB, from a 256-entry table built once.
std::array<std::uint8_t, 3> viridis_rgb8(double t);

}  // namespace hfgrid
