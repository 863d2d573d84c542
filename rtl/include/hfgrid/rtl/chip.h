// The chip's digital part: APB slave, register block, cell-configuration memory, array control,
// settle timer, SAR ADC logic, readout engine and descent step unit, wired together, with the
// analog interface the analog core attaches to (docs/chip.md, "Analog interface").
//
// W x H cells (compile-time), B-bit SAR ADCs (6..14), K of them working in parallel (an
// elaboration constant given to the constructor, 1..256 dividing W; readout.h). Configurations
// built into hfgrid::rtl: 16x16, 64x64, 100x100, 128x128 and 256x256, each with 8-, 10- and
// 12-bit ADCs (built_chips.h; see the aliases at the end), any K.
#pragma once

#include "hfgrid/rtl/apb_slave.h"
#include "hfgrid/rtl/array_control.h"
#include "hfgrid/rtl/cell_memory.h"
#include "hfgrid/rtl/descent_unit.h"
#include "hfgrid/rtl/readout.h"
#include "hfgrid/rtl/register_block.h"
#include "hfgrid/rtl/sar_adc.h"
#include "hfgrid/rtl/settle_timer.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H, unsigned B>
class Chip : public sc_module {
 public:
  using G = Geometry<W, H>;
  static constexpr unsigned kWidth = W, kHeight = H, kAdcBits = B;
  static constexpr unsigned kCells = G::kCells, kNodeBits = G::kNodeBits;
  static constexpr unsigned kHEdges = G::kHEdges, kVEdges = G::kVEdges;
  using Node = sc_uint<kNodeBits>;
  using Code = sc_uint<B>;
  using Adc = SarAdc<B, kNodeBits>;
  static constexpr unsigned kConversionCycles = Adc::kConversionCycles;

  // ---- APB (AMBA 3) ----
  sc_in<bool> pclk{"pclk"};
  sc_in<bool> presetn{"presetn"};
  sc_in<bool> psel{"psel"};
  sc_in<bool> penable{"penable"};
  sc_in<bool> pwrite{"pwrite"};
  sc_in<Word> paddr{"paddr"};
  sc_in<Word> pwdata{"pwdata"};
  sc_out<Word> prdata{"prdata"};
  sc_out<bool> pready{"pready"};
  sc_out<bool> pslverr{"pslverr"};
  sc_out<bool> irq{"irq"};

  // ---- analog interface ----
  sc_out<sc_bv<kCells>> clamp_hi{"clamp_hi"};     ///< cell i switched to V_high
  sc_out<sc_bv<kCells>> clamp_lo{"clamp_lo"};     ///< cell i switched to ground
  sc_out<sc_bv<kHEdges>> h_edge_en{"h_edge_en"};  ///< x-channels, ring included
  sc_out<sc_bv<kVEdges>> v_edge_en{"v_edge_en"};  ///< y-channels, ring included
  sc_out<sc_uint<regmap::kGateDacBits>> gate_dac{"gate_dac"};
  sc_out<sc_uint<regmap::kClampDacBits>> clamp_dac{"clamp_dac"};
  // one element per converter (lane j serves the columns x with x mod K == j)
  sc_vector<sc_out<Node>> adc_mux{"adc_mux"};
  sc_vector<sc_out<bool>> adc_sample{"adc_sample"};
  sc_vector<sc_out<Code>> sar_dac{"sar_dac"};
  sc_vector<sc_in<bool>> comp{"comp"};

  /// A chip with `adc_lanes` SAR converters; SC_REPORT_ERROR (an sc_report exception) unless
  /// regmap::adc_lanes_valid(W, adc_lanes).
  explicit Chip(const sc_module_name& name, unsigned adc_lanes = 1);

  unsigned adc_lanes() const { return lanes_; }
  unsigned fifo_depth() const { return regmap::fifo_depth(lanes_); }

  void trace(sc_trace_file* tf) const;

 private:
  const unsigned lanes_;
  ApbSlave apb_{"apb"};
  RegisterBlock<W, H, B> regs_;
  CellMemory<W, H> cells_{"cells"};
  ArrayControl<W, H> array_{"array"};
  SettleTimer timer_{"timer"};
  sc_vector<Adc> adc_{"adc"};
  Readout<W, H, B> readout_;
  DescentUnit<W, H, B> descent_{"descent"};

  static unsigned checked_lanes(unsigned lanes) {
    if (!regmap::adc_lanes_valid(W, lanes)) {
      SC_REPORT_ERROR("hfgrid/rtl/chip", "adc_lanes must be 1..256 and divide the array width");
      return 1;
    }
    return lanes;
  }

  using Addr = typename CellMemory<W, H>::Addr;
  using Level = typename Readout<W, H, B>::Level;

  sc_signal<bool> req_sel_{"req_sel"}, req_write_{"req_write"}, rsp_ready_{"rsp_ready"}, rsp_err_{"rsp_err"};
  sc_signal<Word> req_addr_{"req_addr"}, req_wdata_{"req_wdata"}, rsp_rdata_{"rsp_rdata"};
  sc_signal<Addr> cell_addr_{"cell_addr"};
  sc_signal<bool> cell_we_{"cell_we"}, cell_clear_{"cell_clear"}, cell_apply_{"cell_apply"};
  sc_signal<bool> has_goal_{"has_goal"}, cell_pending_{"cell_pending"};
  sc_signal<Word> cell_rdata_{"cell_rdata"};
  sc_signal<Node> probe_addr_{"probe_addr"};
  sc_signal<sc_uint<kCellCodeBits>> probe_code_{"probe_code"};
  sc_vector<sc_signal<sc_bv<kCells>>> plane_{"plane", kCellCodeBits};
  sc_signal<bool> gate_we_{"gate_we"}, clamp_we_{"clamp_we"};
  sc_signal<bool> cycles_we_{"cycles_we"}, settle_start_{"settle_start"}, settle_busy_{"settle_busy"};
  sc_signal<bool> settle_done_{"settle_done"};
  sc_signal<sc_uint<regmap::kSettleCycleBits>> settle_cycles_{"settle_cycles"};
  sc_signal<bool> single_start_{"single_start"}, origin_we_{"origin_we"}, end_we_{"end_we"};
  sc_signal<bool> burst_start_{"burst_start"}, fifo_pop_{"fifo_pop"}, fifo_pop_pair_{"fifo_pop_pair"};
  sc_signal<bool> single_busy_{"single_busy"}, single_done_{"single_done"}, single_valid_{"single_valid"};
  sc_signal<Code> single_result_{"single_result"};
  sc_signal<Node> single_node_{"single_node"};
  sc_signal<bool> burst_active_{"burst_active"}, burst_done_{"burst_done"};
  sc_signal<Word> burst_origin_{"burst_origin"}, burst_end_{"burst_end"}, fifo_head_{"fifo_head"},
      fifo_head2_{"fifo_head2"};
  sc_signal<Level> fifo_level_{"fifo_level"};
  sc_signal<bool> desc_start_{"desc_start"}, desc_busy_{"desc_busy"}, desc_done_{"desc_done"};
  sc_signal<Node> desc_centre_{"desc_centre"};
  sc_signal<Word> desc_result_{"desc_result"}, desc_codes_{"desc_codes"};
  sc_signal<bool> desc_conv_start_{"desc_conv_start"};
  sc_signal<Node> desc_conv_node_{"desc_conv_node"};
  sc_vector<sc_signal<bool>> adc_start_{"adc_start"}, adc_done_{"adc_done"}, adc_busy_{"adc_busy"};
  sc_vector<sc_signal<Node>> adc_node_{"adc_node"};
  sc_vector<sc_signal<Code>> adc_result_{"adc_result"};
  sc_signal<bool> serial_done_{"serial_done"};
  sc_signal<Code> serial_result_{"serial_result"};
};

template <unsigned W, unsigned H, unsigned B>
Chip<W, H, B>::Chip(const sc_module_name& name, unsigned adc_lanes)
    : sc_module(name),
      lanes_(checked_lanes(adc_lanes)),
      regs_("regs", lanes_, regmap::fifo_depth(lanes_)),
      readout_("readout", lanes_) {
  adc_mux.init(lanes_), adc_sample.init(lanes_), sar_dac.init(lanes_), comp.init(lanes_);
  adc_.init(lanes_);
  adc_start_.init(lanes_), adc_done_.init(lanes_), adc_busy_.init(lanes_), adc_node_.init(lanes_);
  adc_result_.init(lanes_);
  apb_.pclk(pclk), apb_.presetn(presetn), apb_.psel(psel), apb_.penable(penable), apb_.pwrite(pwrite);
  apb_.paddr(paddr), apb_.pwdata(pwdata), apb_.prdata(prdata), apb_.pready(pready), apb_.pslverr(pslverr);
  apb_.req_sel(req_sel_), apb_.req_write(req_write_), apb_.req_addr(req_addr_), apb_.req_wdata(req_wdata_);
  apb_.rsp_ready(rsp_ready_), apb_.rsp_rdata(rsp_rdata_), apb_.rsp_err(rsp_err_);

  regs_.clk(pclk), regs_.rst_n(presetn);
  regs_.req_sel(req_sel_), regs_.req_write(req_write_), regs_.req_addr(req_addr_),
      regs_.req_wdata(req_wdata_);
  regs_.rsp_ready(rsp_ready_), regs_.rsp_rdata(rsp_rdata_), regs_.rsp_err(rsp_err_);
  regs_.cell_addr(cell_addr_), regs_.cell_we(cell_we_), regs_.cell_clear(cell_clear_);
  regs_.cell_apply(cell_apply_), regs_.cell_rdata(cell_rdata_), regs_.has_goal(has_goal_);
  regs_.cell_pending(cell_pending_);
  regs_.gate_we(gate_we_), regs_.clamp_we(clamp_we_), regs_.gate_dac(gate_dac), regs_.clamp_dac(clamp_dac);
  regs_.cycles_we(cycles_we_), regs_.settle_start(settle_start_), regs_.settle_cycles(settle_cycles_);
  regs_.settle_busy(settle_busy_), regs_.settle_done(settle_done_);
  regs_.single_start(single_start_), regs_.origin_we(origin_we_), regs_.end_we(end_we_);
  regs_.burst_start(burst_start_), regs_.fifo_pop(fifo_pop_), regs_.fifo_pop_pair(fifo_pop_pair_);
  regs_.single_busy(single_busy_), regs_.single_done(single_done_), regs_.single_result(single_result_);
  regs_.single_valid(single_valid_), regs_.single_node(single_node_);
  regs_.burst_active(burst_active_), regs_.burst_done(burst_done_), regs_.burst_origin(burst_origin_);
  regs_.burst_end(burst_end_), regs_.fifo_level(fifo_level_), regs_.fifo_head(fifo_head_),
      regs_.fifo_head2(fifo_head2_);
  regs_.desc_start(desc_start_), regs_.desc_busy(desc_busy_), regs_.desc_done(desc_done_);
  regs_.desc_centre(desc_centre_), regs_.desc_result(desc_result_), regs_.desc_codes(desc_codes_);
  regs_.irq(irq);

  cells_.clk(pclk), cells_.rst_n(presetn), cells_.we(cell_we_), cells_.clear(cell_clear_),
      cells_.apply(cell_apply_);
  cells_.addr(cell_addr_), cells_.wdata(req_wdata_), cells_.rdata(cell_rdata_);
  cells_.probe_addr(probe_addr_), cells_.probe_code(probe_code_), cells_.has_goal(has_goal_),
      cells_.pending(cell_pending_);
  cells_.plane.bind(plane_);

  array_.clk(pclk), array_.rst_n(presetn), array_.plane.bind(plane_), array_.wdata(req_wdata_);
  array_.gate_we(gate_we_), array_.clamp_we(clamp_we_), array_.gate_dac(gate_dac),
      array_.clamp_dac(clamp_dac);
  array_.clamp_hi(clamp_hi), array_.clamp_lo(clamp_lo), array_.h_edge_en(h_edge_en),
      array_.v_edge_en(v_edge_en);

  timer_.clk(pclk), timer_.rst_n(presetn), timer_.wdata(req_wdata_), timer_.cycles_we(cycles_we_);
  timer_.start(settle_start_), timer_.cycles(settle_cycles_), timer_.busy(settle_busy_),
      timer_.done(settle_done_);

  for (unsigned j = 0; j < lanes_; ++j) {
    Adc& a = adc_[j];
    a.clk(pclk), a.rst_n(presetn), a.start(adc_start_[j]), a.node(adc_node_[j]), a.comp(comp[j]);
    a.mux_addr(adc_mux[j]), a.sample(adc_sample[j]), a.dac_code(sar_dac[j]), a.result(adc_result_[j]);
    a.done(adc_done_[j]), a.busy(adc_busy_[j]);
  }

  readout_.clk(pclk), readout_.rst_n(presetn), readout_.wdata(req_wdata_),
      readout_.single_start(single_start_);
  readout_.origin_we(origin_we_), readout_.end_we(end_we_), readout_.burst_start(burst_start_);
  readout_.fifo_pop(fifo_pop_), readout_.fifo_pop_pair(fifo_pop_pair_),
      readout_.desc_conv_start(desc_conv_start_), readout_.desc_conv_node(desc_conv_node_);
  readout_.lane_done.bind(adc_done_), readout_.lane_result.bind(adc_result_),
      readout_.lane_busy.bind(adc_busy_);
  readout_.lane_start.bind(adc_start_), readout_.lane_node.bind(adc_node_);
  readout_.serial_done(serial_done_), readout_.serial_result(serial_result_);
  readout_.single_busy(single_busy_);
  readout_.single_done(single_done_), readout_.single_result(single_result_),
      readout_.single_valid(single_valid_);
  readout_.single_node(single_node_), readout_.burst_active(burst_active_), readout_.burst_done(burst_done_);
  readout_.origin(burst_origin_), readout_.end(burst_end_), readout_.fifo_level(fifo_level_);
  readout_.fifo_head(fifo_head_), readout_.fifo_head2(fifo_head2_);

  descent_.clk(pclk), descent_.rst_n(presetn), descent_.wdata(req_wdata_), descent_.start(desc_start_);
  descent_.probe_code(probe_code_), descent_.adc_done(serial_done_), descent_.adc_result(serial_result_);
  descent_.probe_addr(probe_addr_), descent_.conv_start(desc_conv_start_),
      descent_.conv_node(desc_conv_node_);
  descent_.busy(desc_busy_), descent_.done(desc_done_), descent_.centre(desc_centre_);
  descent_.result(desc_result_), descent_.codes(desc_codes_);
}

template <unsigned W, unsigned H, unsigned B>
void Chip<W, H, B>::trace(sc_trace_file* tf) const {
  if (tf == nullptr) return;
  trace_sig(tf, pclk), trace_sig(tf, presetn), trace_sig(tf, irq);
  trace_vec(tf, adc_mux), trace_vec(tf, adc_sample), trace_vec(tf, sar_dac), trace_vec(tf, comp);
  apb_.trace(tf);
  regs_.trace(tf);
  cells_.trace(tf);
  array_.trace(tf);
  timer_.trace(tf);
  for (const Adc& a : adc_) a.trace(tf);
  readout_.trace(tf);
  descent_.trace(tf);
}

// The configurations built into hfgrid::rtl (rtl/src/chip_*.cpp).
extern template class Chip<16, 16, 8>;
extern template class Chip<16, 16, 10>;
extern template class Chip<16, 16, 12>;
extern template class Chip<64, 64, 8>;
extern template class Chip<64, 64, 10>;
extern template class Chip<64, 64, 12>;
extern template class Chip<100, 100, 8>;
extern template class Chip<100, 100, 10>;
extern template class Chip<100, 100, 12>;
extern template class Chip<128, 128, 8>;
extern template class Chip<128, 128, 10>;
extern template class Chip<128, 128, 12>;
extern template class Chip<256, 256, 8>;
extern template class Chip<256, 256, 10>;
extern template class Chip<256, 256, 12>;

using Chip16x16Adc8 = Chip<16, 16, 8>;
using Chip16x16Adc10 = Chip<16, 16, 10>;
using Chip16x16Adc12 = Chip<16, 16, 12>;
using Chip64x64Adc8 = Chip<64, 64, 8>;
using Chip64x64Adc10 = Chip<64, 64, 10>;
using Chip64x64Adc12 = Chip<64, 64, 12>;
using Chip100x100Adc12 = Chip<100, 100, 12>;
using Chip128x128Adc12 = Chip<128, 128, 12>;
using Chip256x256Adc12 = Chip<256, 256, 12>;

}  // namespace hfgrid::rtl
