// The chip-level testbench: clock, reset, the chip, the APB bus-functional master and the
// analog model, and one scenario thread. A scenario that fails a check makes the run exit 1.
#pragma once

#include <functional>
#include <systemc>

#include "analog_model.h"
#include "apb_master.h"
#include "hfgrid/rtl/chip.h"
#include "hfgrid/rtl/chip_pins.h"
#include "tb_context.h"

namespace hfgrid::tb {

template <unsigned W, unsigned H, unsigned B>
class TbTop : public sc_core::sc_module, public TbContext {
 public:
  using Chip = rtl::Chip<W, H, B>;
  using Node = typename Chip::Node;

  SC_HAS_PROCESS(TbTop);
  TbTop(const sc_core::sc_module_name& name, Scenario scenario, unsigned adc_lanes)
      : sc_core::sc_module(name),
        scenario_(scenario),
        pins_(adc_lanes),
        chip_("chip", adc_lanes),
        model_("analog", W * H, W, adc_lanes) {
    pins_.bind(chip_, clk_);
    master_.pclk(clk_), master_.psel(pins_.psel), master_.penable(pins_.penable),
        master_.pwrite(pins_.pwrite);
    master_.paddr(pins_.paddr), master_.pwdata(pins_.pwdata), master_.prdata(pins_.prdata),
        master_.pready(pins_.pready);
    master_.pslverr(pins_.pslverr);
    model_.clk(clk_), model_.mux.bind(pins_.adc_mux), model_.sample.bind(pins_.adc_sample),
        model_.dac.bind(pins_.sar_dac);
    model_.clamp_dac(pins_.clamp_dac), model_.comp.bind(pins_.comp);
    SC_THREAD(run);
  }

  void trace(sc_core::sc_trace_file* tf) const { chip_.trace(tf); }
  bool finished() const { return finished_; }

  unsigned width() const override { return W; }
  unsigned height() const override { return H; }
  unsigned adc_bits() const override { return B; }
  unsigned adc_lanes() const override { return chip_.adc_lanes(); }
  rtl::BusInterface& bus() override { return master_; }
  ApbMaster& apb() override { return master_; }
  AnalogState& analog() override { return model_; }
  void wait_cycles(unsigned n) override {
    for (unsigned i = 0; i < n; ++i) sc_core::wait(clk_.posedge_event());
  }
  std::uint64_t cycle() const override {
    return static_cast<std::uint64_t>(sc_core::sc_time_stamp() / clk_.period()) + 1;
  }
  bool irq() override { return settle(), pins_.irq.read(); }
  void async_reset(const std::function<void()>& during_reset) override {
    sc_core::wait(clk_.posedge_event());
    sc_core::wait(3, sc_core::SC_NS);  // between edges: the reset is asynchronous
    pins_.presetn.write(false);
    sc_core::wait(1, sc_core::SC_NS);
    during_reset();
    sc_core::wait(clk_.posedge_event());
    sc_core::wait(clk_.posedge_event());
    sc_core::wait(2, sc_core::SC_NS);
    pins_.presetn.write(true);
    sc_core::wait(clk_.posedge_event());
  }
  std::vector<bool> clamp_hi() override { return settle(), bits(pins_.clamp_hi.read()); }
  std::vector<bool> clamp_lo() override { return settle(), bits(pins_.clamp_lo.read()); }
  std::vector<bool> h_edge_en() override { return settle(), bits(pins_.h_edge_en.read()); }
  std::vector<bool> v_edge_en() override { return settle(), bits(pins_.v_edge_en.read()); }
  unsigned gate_dac() override { return settle(), pins_.gate_dac.read().to_uint(); }
  unsigned clamp_dac() override { return settle(), pins_.clamp_dac.read().to_uint(); }

 private:
  Scenario scenario_;
  bool finished_ = false;
  sc_core::sc_clock clk_{"clk", 10, sc_core::SC_NS};
  rtl::ChipPins<W, H, B> pins_;
  Chip chip_;
  ApbMaster master_{"apb_master"};
  AnalogModel<B, Chip::kNodeBits> model_;

  template <int N>
  static std::vector<bool> bits(const sc_dt::sc_bv<N>& v) {
    std::vector<bool> out(N);
    for (int i = 0; i < N; ++i) out[static_cast<std::size_t>(i)] = v.get_bit(i) != 0;
    return out;
  }

  // Lets the delta cycles of the current edge run (register -> output logic -> port).
  static void settle() {
    for (int i = 0; i < 4; ++i) sc_core::wait(sc_core::SC_ZERO_TIME);
  }

  void run() {
    pins_.presetn.write(false);
    pins_.psel.write(false);
    pins_.penable.write(false);
    wait_cycles(3);
    sc_core::wait(2, sc_core::SC_NS);
    pins_.presetn.write(true);
    wait_cycles(1);
    scenario_(*this);
    for (const std::string& v : master_.violations()) check(false, "APB: " + v);
    for (const std::string& v : model_.violations) check(false, "analog: " + v);
    finished_ = true;
    sc_core::sc_stop();
  }
};

}  // namespace hfgrid::tb
