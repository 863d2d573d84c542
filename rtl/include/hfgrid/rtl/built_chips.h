// The chip configurations hfgrid::rtl builds (rtl/src/chip_*.cpp), and so the ones the emulated
// chip, the CLI's --array / --adc-bits and the sweeps' cosim runs offer. Plain C++, no SystemC:
// the host checks a request against this list before it elaborates anything. Any other size
// instantiates from rtl/chip.h (docs/chip.md, "Sizes").
#pragma once

#ifndef __SYNTHESIS__
#include <cstddef>
#include <string>
#endif

namespace hfgrid::rtl {

/// Square arrays of N x N cells: the paper's prototype is 100 x 100 (Connolly & Grupen 1993 §5.1),
/// the shared street maps are 256 x 256.
inline constexpr unsigned kBuiltArrays[] = {16, 64, 100, 128, 256};
/// SAR ADC resolutions, bits.
inline constexpr unsigned kBuiltAdcBits[] = {8, 10, 12};

constexpr bool is_built_array(unsigned n) {
  for (unsigned a : kBuiltArrays)
    if (a == n) return true;
  return false;
}
constexpr bool is_built_adc_bits(unsigned b) {
  for (unsigned a : kBuiltAdcBits)
    if (a == b) return true;
  return false;
}

#ifndef __SYNTHESIS__  // host-side text, not hardware
/// "a, b or c" for the values of `list` (error messages and help texts).
template <std::size_t N>
std::string list_text(const unsigned (&list)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i)
    out += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::to_string(list[i]);
  return out;
}
/// "16, 64, 100, 128 or 256".
inline std::string built_arrays_text() { return list_text(kBuiltArrays); }
/// "8, 10 or 12".
inline std::string built_adc_bits_text() { return list_text(kBuiltAdcBits); }
#endif

}  // namespace hfgrid::rtl
