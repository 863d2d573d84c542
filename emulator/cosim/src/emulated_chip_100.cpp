// The 100x100 emulated chips (8-, 10- and 12-bit ADCs).
#include "chip_sim.h"

namespace hfgrid::cosim::detail {

template <>
std::unique_ptr<ChipSim> make_sim<100>(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                       SimOptions options) {
  return make_sim_bits<100, 100>(cfg, period, engine, options);
}

}  // namespace hfgrid::cosim::detail
