// What a chip-level scenario sees of its testbench: the bus (through the host-facing
// BusInterface, driven by the APB bus-functional master), the clock, reset, the interrupt line,
// the analog interface outputs and the analog model's node voltages. Scenarios are plain C++
// running in an SC_THREAD; they are written once and run on every chip configuration.
#pragma once

#include <cstdint>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "analog_model.h"
#include "apb_master.h"
#include "checker.h"
#include "hfgrid/rtl/bus_interface.h"

namespace hfgrid::tb {

class TbContext {
 public:
  virtual ~TbContext() = default;
  virtual unsigned width() const = 0;
  virtual unsigned height() const = 0;
  virtual unsigned adc_bits() const = 0;
  /// SAR converters working in parallel (K).
  virtual unsigned adc_lanes() const = 0;
  unsigned cells() const { return width() * height(); }
  /// Entries of the burst FIFO.
  unsigned fifo_depth() const { return rtl::regmap::fifo_depth(adc_lanes()); }

  virtual rtl::BusInterface& bus() = 0;
  virtual ApbMaster& apb() = 0;
  virtual AnalogState& analog() = 0;

  /// Waits `n` rising clock edges.
  virtual void wait_cycles(unsigned n) = 0;
  /// Index of the latest rising clock edge (the first edge, at t = 0, is edge 1).
  virtual std::uint64_t cycle() const = 0;
  /// Asserts PRESETn asynchronously (between clock edges), checks `during_reset` while it is
  /// held (before any further clock edge), then releases it.
  virtual void async_reset(const std::function<void()>& during_reset) = 0;
  // The outputs below are read after the current clock edge has settled (its delta cycles have
  // run), i.e. the values the chip drives during the cycle that follows the edge.
  virtual bool irq() = 0;
  virtual std::vector<bool> clamp_hi() = 0;
  virtual std::vector<bool> clamp_lo() = 0;
  virtual std::vector<bool> h_edge_en() = 0;
  virtual std::vector<bool> v_edge_en() = 0;
  virtual unsigned gate_dac() = 0;
  virtual unsigned clamp_dac() = 0;

  Checker check;
  std::mt19937_64 rng{12345};
};

using Scenario = void (*)(TbContext&);

struct ScenarioEntry {
  const char* name;
  Scenario run;
  const char* what;
};

/// Every chip-level scenario (tb_scenarios_*.cpp).
const std::vector<ScenarioEntry>& scenarios();

}  // namespace hfgrid::tb
