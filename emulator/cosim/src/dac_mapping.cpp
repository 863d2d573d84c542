#include "hfgrid/cosim/dac_mapping.h"

#include <cmath>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::cosim {

namespace {
constexpr unsigned kGateFull = (1u << rtl::regmap::kGateDacBits) - 1;    // 255
constexpr unsigned kClampFull = (1u << rtl::regmap::kClampDacBits) - 1;  // 1023
}  // namespace

double gate_dac_zero_volt(const emulator::EmulatorParams& params) {
  const emulator::ProcessParams& p = params.process;
  const double w_um = emulator::channel_w_um(p, params.body_effect);
  const double sigma_vt_volt = p.a_vt_volt_um / std::sqrt(w_um * p.l_um);  // Pelgrom 1989, eq. (8)
  const double v0 =
      p.v_high_volt + emulator::threshold_volt(p, params.body_effect, p.v_high_volt) + 4.0 * sigma_vt_volt;
  if (!(p.v_gate_volt > v0))
    throw InputError("v_gate_volt (--v-gate): " + std::to_string(p.v_gate_volt) +
                     " V leaves the gate DAC no range: it must exceed V_high + Vt(V_high) + 4 sigma(Vt) = " +
                     std::to_string(v0) + " V, so that every channel conducts over the signal range");
  return v0;
}

double gate_dac_conductance_ratio(const emulator::EmulatorParams& params, unsigned code) {
  const emulator::ProcessParams& p = params.process;
  return emulator::mid_overdrive_volt(p, params.body_effect, gate_dac_volt(params, code)) /
         emulator::mid_overdrive_volt(p, params.body_effect, p.v_gate_volt);
}

double gate_dac_volt(const emulator::EmulatorParams& params, unsigned code) {
  if (code == 0 || code > kGateFull)
    throw InputError("gate DAC code " + std::to_string(code) + ": must be in 1.." +
                     std::to_string(kGateFull));
  const double v0 = gate_dac_zero_volt(params);
  return v0 + (params.process.v_gate_volt - v0) * code / static_cast<double>(kGateFull);
}

double clamp_dac_volt(const emulator::EmulatorParams& params, unsigned code) {
  if (code == 0 || code > kClampFull)
    throw InputError("clamp DAC code " + std::to_string(code) + ": must be in 1.." +
                     std::to_string(kClampFull));
  return params.process.v_high_volt * code / static_cast<double>(kClampFull);
}

double sar_dac_volt(double v_high_volt, unsigned code, unsigned adc_bits) {
  return v_high_volt * code / static_cast<double>(1u << adc_bits);
}

unsigned ideal_adc_code(double v_volt, double v_high_volt, unsigned adc_bits) {
  // The SAR's binary search with the same comparison as the analog core (comp = V >= V_dac), so
  // the result is bit-exact with the chip's for the same held voltage, boundaries included.
  unsigned code = 0;
  for (int bit = static_cast<int>(adc_bits) - 1; bit >= 0; --bit) {
    const unsigned trial = code | (1u << bit);
    if (v_volt >= sar_dac_volt(v_high_volt, trial, adc_bits)) code = trial;
  }
  return code;
}

}  // namespace hfgrid::cosim
