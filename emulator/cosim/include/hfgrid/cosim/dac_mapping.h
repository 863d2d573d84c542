// The chip's DAC mappings: gate DAC code -> channel gate voltage, clamp DAC code -> V_high, and
// the SAR ADC's capacitive DAC. Plain C++ (no SystemC), shared by the analog core, the testbench
// and the documentation (docs/cosim.md, "DAC mappings").
//
// Gate DAC (8 bits, codes 1..255): the gate voltage of every on channel,
//     V_gate(code) = V_gate,0 + (V_gate,preset - V_gate,0) * code / 255,
// from a bottom reference V_gate,0 to the preset's gate voltage (process.h: 5 V for "2um", 1.2 V
// for "65nm", the supplies) at code 255. The bottom reference keeps every channel conducting over
// the whole signal range at every code: it is the gate voltage at which a channel with its source
// at the top of the range, V_s = V_high,preset, and a threshold 4 sigma above nominal just turns on,
//     V_gate,0 = V_high,preset + Vt(V_high,preset) + 4 A_VT / sqrt(W L)
// (body effect as process.h's threshold_volt; Pelgrom et al. 1989 eq. (8) for sigma). A channel
// that cuts off inside the signal range would leave nodes floating: a different circuit, not a
// weaker one. The level-1 small-signal conductance at the linearisation point V_s = V_high/2 is
// KP (W/L) (V_gate - V_high/2 - Vt(V_high/2)) (Shichman & Hodges 1968; docs/analog-model.md), so
// g(code) = g_on (V_gate(code) - V_mid) / (V_gate,preset - V_mid), V_mid = V_high/2 + Vt(V_high/2):
// affine in the code, g_on = 1 / r_on_ohm at code 255 (the preset's R_on). "2um": g(1) = 0.18 g_on,
// the reset code 128 0.59 g_on; "65nm": g(1) = 0.64 g_on, g(128) = 0.82 g_on (a 1.2 V supply leaves
// little headroom).
//
// Clamp DAC (10 bits, codes 1..1023): V_high(code) = V_high,preset * code / 1023 (code 1023, the
// reset value, is the preset's V_high: 1.0 V "2um", 0.5 V "65nm"), as the rtl testbench's ideal
// model (testbench/rtl/analog_model.h). V_high is the ring, obstacle and source clamp and the ADC's
// full scale.
//
// SAR capacitive DAC (B bits): V_dac(code) = V_high * code / 2^B (binary-weighted capacitor array
// referenced to V_high; Razavi, Principles of Data Conversion System Design, 1995, §6.4), so the
// ideal conversion is floor(V_held / V_high * 2^B) clipped to [0, 2^B - 1] (docs/chip.md, "ADC").
#pragma once

#include <cstdint>

#include "hfgrid/emulator/process.h"

namespace hfgrid::cosim {

/// The bottom reference of the gate DAC, V_gate,0 (volts). Throws InputError when the preset's
/// gate voltage is not above it (no DAC range).
double gate_dac_zero_volt(const emulator::EmulatorParams& params);
/// The nominal linear-model channel conductance at gate DAC `code` relative to code 255.
double gate_dac_conductance_ratio(const emulator::EmulatorParams& params, unsigned code);
/// The gate voltage of gate DAC `code` (volts). Throws InputError for code 0 or > 255.
double gate_dac_volt(const emulator::EmulatorParams& params, unsigned code);
/// V_high of clamp DAC `code` (volts). Throws InputError for code 0 or > 1023.
double clamp_dac_volt(const emulator::EmulatorParams& params, unsigned code);
/// The SAR DAC voltage of `code` for a B-bit converter with full scale v_high_volt (volts).
double sar_dac_volt(double v_high_volt, unsigned code, unsigned adc_bits);
/// The ideal B-bit conversion of v_volt: floor(v / V_high * 2^B) clipped to [0, 2^B - 1].
unsigned ideal_adc_code(double v_volt, double v_high_volt, unsigned adc_bits);

}  // namespace hfgrid::cosim
