#include "tb_scenarios.h"

namespace hfgrid::tb {

const std::vector<ScenarioEntry>& scenarios() {
  static const std::vector<ScenarioEntry> list = {
      {"protocol", scenario_protocol, "APB back-to-back, idle cycles, wait states, every PSLVERR cause"},
      {"reset", scenario_reset, "reset values of every register and output, asynchronous reset"},
      {"irq", scenario_irq, "settle timing, interrupts set, masked and cleared"},
      {"bad_input", scenario_bad_input, "bad inputs: PSLVERR, error bit, no change, chip still answers"},
      {"cells", scenario_cells, "cell memory random patterns over the whole array, analog controls"},
      {"autoinc", scenario_autoinc, "CELL_ADDR auto-increment across word and row boundaries"},
      {"shadow", scenario_shadow, "shadow cell memory: APPLY, SETTLE applies, writes while busy, CLEAR"},
      {"adc", scenario_adc, "single conversions: ramp, code boundaries, full scale, timing"},
      {"burst", scenario_burst, "burst readout order, FIFO back-pressure, rectangles"},
      {"packed", scenario_packed, "FIFO_PACKED: two codes a read, odd counts, CAPS_READOUT, read-out time"},
      {"descent", scenario_descent, "descent step unit against a software reference on random fields"},
      {"speed", scenario_speed, "simulation speed (cycles/s), idle and burst readout; not a ctest test"},
  };
  return list;
}

}  // namespace hfgrid::tb
