// The chip-level testbench: clock, reset, the chip, the APB bus-functional master and the
// analog model, and one scenario thread. A scenario that fails a check makes the run exit 1.
#pragma once

#include <functional>
#include <systemc>

#include "analog_model.h"
#include "apb_master.h"
#include "hfgrid/rtl/chip.h"
#include "tb_context.h"

namespace hfgrid::tb {

template <unsigned W, unsigned H, unsigned B>
class TbTop : public sc_core::sc_module, public TbContext {
 public:
  using Chip = rtl::Chip<W, H, B>;
  using Node = typename Chip::Node;

  SC_HAS_PROCESS(TbTop);
  TbTop(const sc_core::sc_module_name& name, Scenario scenario)
      : sc_core::sc_module(name), scenario_(scenario), model_("analog", W * H) {
    chip_.pclk(clk_), chip_.presetn(rst_n_), chip_.psel(psel_), chip_.penable(penable_),
        chip_.pwrite(pwrite_);
    chip_.paddr(paddr_), chip_.pwdata(pwdata_), chip_.prdata(prdata_), chip_.pready(pready_);
    chip_.pslverr(pslverr_), chip_.irq(irq_), chip_.clamp_hi(clamp_hi_), chip_.clamp_lo(clamp_lo_);
    chip_.h_edge_en(h_edge_), chip_.v_edge_en(v_edge_), chip_.gate_dac(gate_dac_),
        chip_.clamp_dac(clamp_dac_);
    chip_.adc_mux(adc_mux_), chip_.adc_sample(adc_sample_), chip_.sar_dac(sar_dac_), chip_.comp(comp_);
    master_.pclk(clk_), master_.psel(psel_), master_.penable(penable_), master_.pwrite(pwrite_);
    master_.paddr(paddr_), master_.pwdata(pwdata_), master_.prdata(prdata_), master_.pready(pready_);
    master_.pslverr(pslverr_);
    model_.clk(clk_), model_.mux(adc_mux_), model_.sample(adc_sample_), model_.dac(sar_dac_);
    model_.clamp_dac(clamp_dac_), model_.comp(comp_);
    SC_THREAD(run);
  }

  void trace(sc_core::sc_trace_file* tf) const { chip_.trace(tf); }
  bool finished() const { return finished_; }

  unsigned width() const override { return W; }
  unsigned height() const override { return H; }
  unsigned adc_bits() const override { return B; }
  rtl::BusInterface& bus() override { return master_; }
  ApbMaster& apb() override { return master_; }
  AnalogState& analog() override { return model_; }
  void wait_cycles(unsigned n) override {
    for (unsigned i = 0; i < n; ++i) sc_core::wait(clk_.posedge_event());
  }
  std::uint64_t cycle() const override {
    return static_cast<std::uint64_t>(sc_core::sc_time_stamp() / clk_.period()) + 1;
  }
  bool irq() override { return settle(), irq_.read(); }
  void async_reset(const std::function<void()>& during_reset) override {
    sc_core::wait(clk_.posedge_event());
    sc_core::wait(3, sc_core::SC_NS);  // between edges: the reset is asynchronous
    rst_n_.write(false);
    sc_core::wait(1, sc_core::SC_NS);
    during_reset();
    sc_core::wait(clk_.posedge_event());
    sc_core::wait(clk_.posedge_event());
    sc_core::wait(2, sc_core::SC_NS);
    rst_n_.write(true);
    sc_core::wait(clk_.posedge_event());
  }
  std::vector<bool> clamp_hi() override { return settle(), bits(clamp_hi_.read()); }
  std::vector<bool> clamp_lo() override { return settle(), bits(clamp_lo_.read()); }
  std::vector<bool> h_edge_en() override { return settle(), bits(h_edge_.read()); }
  std::vector<bool> v_edge_en() override { return settle(), bits(v_edge_.read()); }
  unsigned gate_dac() override { return settle(), gate_dac_.read().to_uint(); }
  unsigned clamp_dac() override { return settle(), clamp_dac_.read().to_uint(); }

 private:
  Scenario scenario_;
  bool finished_ = false;
  sc_core::sc_clock clk_{"clk", 10, sc_core::SC_NS};
  sc_core::sc_signal<bool> rst_n_{"rst_n"}, psel_{"psel"}, penable_{"penable"}, pwrite_{"pwrite"};
  sc_core::sc_signal<Word> paddr_{"paddr"}, pwdata_{"pwdata"}, prdata_{"prdata"};
  sc_core::sc_signal<bool> pready_{"pready"}, pslverr_{"pslverr"}, irq_{"irq"};
  sc_core::sc_signal<sc_dt::sc_bv<Chip::kCells>> clamp_hi_{"clamp_hi"}, clamp_lo_{"clamp_lo"};
  sc_core::sc_signal<sc_dt::sc_bv<Chip::kHEdges>> h_edge_{"h_edge_en"};
  sc_core::sc_signal<sc_dt::sc_bv<Chip::kVEdges>> v_edge_{"v_edge_en"};
  sc_core::sc_signal<sc_dt::sc_uint<rtl::regmap::kGateDacBits>> gate_dac_{"gate_dac"};
  sc_core::sc_signal<sc_dt::sc_uint<rtl::regmap::kClampDacBits>> clamp_dac_{"clamp_dac"};
  sc_core::sc_signal<Node> adc_mux_{"adc_mux"};
  sc_core::sc_signal<bool> adc_sample_{"adc_sample"}, comp_{"comp"};
  sc_core::sc_signal<typename Chip::Code> sar_dac_{"sar_dac"};
  Chip chip_{"chip"};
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
    rst_n_.write(false);
    psel_.write(false);
    penable_.write(false);
    wait_cycles(3);
    sc_core::wait(2, sc_core::SC_NS);
    rst_n_.write(true);
    wait_cycles(1);
    scenario_(*this);
    for (const std::string& v : master_.violations()) check(false, "APB: " + v);
    for (const std::string& v : model_.violations) check(false, "analog: " + v);
    finished_ = true;
    sc_core::sc_stop();
  }
};

}  // namespace hfgrid::tb
