// Every pin of Chip<W,H,B> but the clock, as a signal, and `bind` that connects a chip to them:
// what a testbench or the emulated chip puts around one chip (docs/chip.md, "Analog interface").
// Not part of the synthesizable design (it is the board, not the chip).
#pragma once

#include "hfgrid/rtl/chip.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H, unsigned B>
struct ChipPins {
  using Chip = rtl::Chip<W, H, B>;

  // ---- APB and irq ----
  sc_signal<bool> presetn{"presetn"}, psel{"psel"}, penable{"penable"}, pwrite{"pwrite"};
  sc_signal<Word> paddr{"paddr"}, pwdata{"pwdata"}, prdata{"prdata"};
  sc_signal<bool> pready{"pready"}, pslverr{"pslverr"}, irq{"irq"};
  // ---- analog interface ----
  sc_signal<sc_bv<Chip::kCells>> clamp_hi{"clamp_hi"}, clamp_lo{"clamp_lo"};
  sc_signal<sc_bv<Chip::kHEdges>> h_edge_en{"h_edge_en"};
  sc_signal<sc_bv<Chip::kVEdges>> v_edge_en{"v_edge_en"};
  sc_signal<sc_uint<regmap::kGateDacBits>> gate_dac{"gate_dac"};
  sc_signal<sc_uint<regmap::kClampDacBits>> clamp_dac{"clamp_dac"};
  // one element per converter
  sc_vector<sc_signal<typename Chip::Node>> adc_mux{"adc_mux"};
  sc_vector<sc_signal<bool>> adc_sample{"adc_sample"}, comp{"comp"};
  sc_vector<sc_signal<typename Chip::Code>> sar_dac{"sar_dac"};

  /// The pins of a chip with `adc_lanes` converters.
  explicit ChipPins(unsigned adc_lanes = 1) {
    adc_mux.init(adc_lanes), adc_sample.init(adc_lanes), comp.init(adc_lanes), sar_dac.init(adc_lanes);
  }

  /// Connects every port of `chip` to these signals, and its PCLK to `pclk`.
  void bind(Chip& chip, sc_core::sc_signal_in_if<bool>& pclk) {
    chip.pclk(pclk), chip.presetn(presetn), chip.psel(psel), chip.penable(penable), chip.pwrite(pwrite);
    chip.paddr(paddr), chip.pwdata(pwdata), chip.prdata(prdata), chip.pready(pready), chip.pslverr(pslverr);
    chip.irq(irq), chip.clamp_hi(clamp_hi), chip.clamp_lo(clamp_lo), chip.h_edge_en(h_edge_en);
    chip.v_edge_en(v_edge_en), chip.gate_dac(gate_dac), chip.clamp_dac(clamp_dac);
    chip.adc_mux.bind(adc_mux), chip.adc_sample.bind(adc_sample), chip.sar_dac.bind(sar_dac);
    chip.comp.bind(comp);
  }
};

}  // namespace hfgrid::rtl
