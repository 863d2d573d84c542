// The emulated chip's SystemC design (emulated_chip.cpp): rtl::Chip<W,H,B>, the analog core, the
// APB transport and, when asked for, the TLM-2.0 target's transactor, behind the size-independent
// ChipSim. Each built array size is instantiated in its own source file (emulated_chip_<N>.cpp),
// so the sizes compile in parallel and a new size costs one file.
#pragma once

#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <systemc>
#include <tlm>

#include "apb_transport.h"
#include "hfgrid/core/error.h"
#include "hfgrid/cosim/analog_core.h"
#include "hfgrid/cosim/emulated_chip.h"
#include "hfgrid/rtl/built_chips.h"
#include "hfgrid/rtl/chip.h"
#include "hfgrid/rtl/chip_pins.h"
#include "tlm_apb_bridge.h"

namespace hfgrid::cosim::detail {

/// What the design holds besides the chip, its analog core and the APB transport.
struct SimOptions {
  bool tlm_target = false;      ///< the TLM-2.0 target socket and its transactor (TlmApbBridge)
  bool reset_at_start = false;  ///< the transactor runs the reset at time 0 (no host to run it)
  /// No SystemC banner and no SC_INFO reports: the process is ours (EmulatedChip; the CLI's JSON on
  /// stdout). A TlmChip leaves a user's platform's report handling alone.
  bool quiet = false;
};

/// The part of the design the owner talks to, independent of the array size.
class ChipSim {
 public:
  virtual ~ChipSim() = default;
  virtual ApbTransport& transport() = 0;
  /// The chip's TLM-2.0 target socket; nullptr without SimOptions::tlm_target.
  virtual tlm::tlm_target_socket<32>* target_socket() = 0;
  virtual bool irq() const = 0;
  virtual const sc_core::sc_signal_in_if<bool>& irq_signal() const = 0;
  virtual std::exception_ptr take_error() = 0;
  virtual void sync_analog() = 0;
  virtual void trace(sc_core::sc_trace_file* tf) = 0;
};

template <unsigned W, unsigned H, unsigned B>
class ChipSimT : public sc_core::sc_module, public ChipSim {
 public:
  using Chip = rtl::Chip<W, H, B>;

  ChipSimT(const sc_core::sc_module_name& name, const CosimConfig& cfg, sc_core::sc_time period,
           AnalogEngine& engine, SimOptions options)
      : sc_core::sc_module(name),
        clk_("pclk", period, 0.5, sc_core::SC_ZERO_TIME, true),
        pins_(cfg.adc_lanes),
        chip_("chip", cfg.adc_lanes),
        transport_("apb_master", period, cfg.max_wait_states),
        core_("analog", engine,
              cfg.mode == StepMode::Cycle ? 1u : (cfg.traced_nodes.empty() ? 0u : cfg.trace_every_cycles),
              cfg.traced_nodes) {
    pins_.bind(chip_, clk_);

    transport_.pclk(clk_), transport_.presetn(pins_.presetn), transport_.psel(pins_.psel),
        transport_.penable(pins_.penable);
    transport_.pwrite(pins_.pwrite), transport_.paddr(pins_.paddr), transport_.pwdata(pins_.pwdata);
    transport_.prdata(pins_.prdata), transport_.pready(pins_.pready), transport_.pslverr(pins_.pslverr),
        transport_.irq(pins_.irq);

    core_.pclk(clk_), core_.clamp_hi(pins_.clamp_hi), core_.clamp_lo(pins_.clamp_lo),
        core_.h_edge_en(pins_.h_edge_en);
    core_.v_edge_en(pins_.v_edge_en), core_.gate_dac(pins_.gate_dac), core_.clamp_dac(pins_.clamp_dac);
    core_.adc_mux.bind(pins_.adc_mux), core_.adc_sample.bind(pins_.adc_sample),
        core_.sar_dac.bind(pins_.sar_dac), core_.comp.bind(pins_.comp);
    if (options.tlm_target) bridge_.emplace("tlm_target", transport_, options.reset_at_start);
  }

  ApbTransport& transport() override { return transport_; }
  tlm::tlm_target_socket<32>* target_socket() override { return bridge_ ? &bridge_->socket : nullptr; }
  bool irq() const override { return pins_.irq.read(); }
  const sc_core::sc_signal_in_if<bool>& irq_signal() const override { return pins_.irq; }
  std::exception_ptr take_error() override {
    std::exception_ptr e = transport_.take_error();
    std::exception_ptr a = core_.take_error();
    return e ? e : a;
  }
  void sync_analog() override { core_.sync(); }
  void trace(sc_core::sc_trace_file* tf) override {
    chip_.trace(tf);
    core_.trace(tf);
  }

 private:
  sc_core::sc_clock clk_;
  rtl::ChipPins<W, H, B> pins_;
  Chip chip_;
  ApbTransport transport_;
  AnalogCore<W, H, B> core_;
  std::optional<TlmApbBridge> bridge_;  ///< drives the pins through transport_
};

template <unsigned W, unsigned H>
std::unique_ptr<ChipSim> make_sim_bits(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                       SimOptions options) {
  switch (cfg.adc_bits) {
    case 8: return std::make_unique<ChipSimT<W, H, 8>>("cosim", cfg, period, engine, options);
    case 10: return std::make_unique<ChipSimT<W, H, 10>>("cosim", cfg, period, engine, options);
    case 12: return std::make_unique<ChipSimT<W, H, 12>>("cosim", cfg, period, engine, options);
    default: break;
  }
  throw InputError("adc_bits (--adc-bits): " + std::to_string(cfg.adc_bits) + " is not built (expected " +
                   rtl::built_adc_bits_text() + ")");
}

/// The design of an N x N array with cfg.adc_bits bits (emulated_chip_<N>.cpp).
template <unsigned N>
std::unique_ptr<ChipSim> make_sim(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                  SimOptions options);
// One explicit specialization per built size (rtl/built_chips.h), each defined in its own file.
template <>
std::unique_ptr<ChipSim> make_sim<16>(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                      SimOptions options);
template <>
std::unique_ptr<ChipSim> make_sim<64>(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                      SimOptions options);
template <>
std::unique_ptr<ChipSim> make_sim<100>(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                       SimOptions options);
template <>
std::unique_ptr<ChipSim> make_sim<128>(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                       SimOptions options);
template <>
std::unique_ptr<ChipSim> make_sim<256>(const CosimConfig& cfg, sc_core::sc_time period, AnalogEngine& engine,
                                       SimOptions options);

/// The process's one elaboration of the chip, for EmulatedChip and TlmChip: validates the
/// configuration (InputError naming the field), builds the analog engine, claims the process's
/// one SystemC design (hfgrid::Error on a second), elaborates the design as a child of the module
/// under construction (if any) and opens the VCD.
class Elaboration {
 public:
  Elaboration(const CosimConfig& cfg, SimOptions options);
  ~Elaboration();  // closes the VCD
  Elaboration(const Elaboration&) = delete;
  Elaboration& operator=(const Elaboration&) = delete;

  sc_core::sc_time period;  ///< PCLK
  std::unique_ptr<AnalogEngine> engine;
  std::unique_ptr<ChipSim> sim;
  sc_core::sc_trace_file* tf = nullptr;

  /// The first error a process stored (the simulation paused there), or null.
  std::exception_ptr take_error() { return sim->take_error(); }
};

}  // namespace hfgrid::cosim::detail
