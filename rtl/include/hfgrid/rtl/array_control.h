// Array control: turns the cell-configuration memory into the analog array's controls, and
// holds the two DAC codes.
//
// Per cell (index x + W * y):  clamp_hi  - switch to V_high (Dirichlet obstacles, sources);
//                              clamp_lo  - switch to ground (goals).
// Per channel (ring included): h_edge_en bit x + (W + 1) * y joins (x - 1, y) and (x, y);
//                              v_edge_en bit x + W * y       joins (x, y - 1) and (x, y);
// x = -1, x = W, y = -1, y = H are the border ring (hard-wired to V_high, never Neumann). A
// channel is on unless an end is a Neumann obstacle: no flux across an obstacle face
// (Connolly & Grupen 1993 §3.1.2). Neumann cells themselves are not clamped (they float,
// isolated), exactly as in the emulator's network; their readout is meaningless.
// gate_dac sets the channels' gate voltage (on-conductance), clamp_dac sets V_high, which is
// also the ADC's full scale.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H>
class ArrayControl : public sc_module {
 public:
  using G = Geometry<W, H>;
  using Plane = sc_bv<G::kCells>;
  using GateCode = sc_uint<regmap::kGateDacBits>;
  using ClampCode = sc_uint<regmap::kClampDacBits>;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_vector<sc_in<Plane>> plane{"plane", kCellCodeBits};
  sc_in<Word> wdata{"wdata"};
  sc_in<bool> gate_we{"gate_we"};
  sc_in<bool> clamp_we{"clamp_we"};
  sc_out<GateCode> gate_dac{"gate_dac"};
  sc_out<ClampCode> clamp_dac{"clamp_dac"};
  sc_out<sc_bv<G::kCells>> clamp_hi{"clamp_hi"};
  sc_out<sc_bv<G::kCells>> clamp_lo{"clamp_lo"};
  sc_out<sc_bv<G::kHEdges>> h_edge_en{"h_edge_en"};
  sc_out<sc_bv<G::kVEdges>> v_edge_en{"v_edge_en"};

  SC_HAS_PROCESS(ArrayControl);
  explicit ArrayControl(const sc_module_name& name) : sc_module(name) {
    SC_METHOD(decode);
    for (auto& p : plane) sensitive << p;
    SC_METHOD(comb);
    sensitive << wdata << gate_we << clamp_we << gate_ << clamp_;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, gate_we), trace_sig(tf, clamp_we), trace_sig(tf, gate_dac), trace_sig(tf, clamp_dac);
    trace_sig(tf, clamp_hi), trace_sig(tf, clamp_lo), trace_sig(tf, h_edge_en), trace_sig(tf, v_edge_en);
  }

 private:
  sc_signal<GateCode> gate_{"gate"}, gate_next_{"gate_next"};
  sc_signal<ClampCode> clamp_{"clamp"}, clamp_next_{"clamp_next"};
  // Decoder working vectors (allocated at elaboration).
  sc_bv<G::kCells> hi_, lo_, neu_;
  sc_bv<G::kHEdges> h_;
  sc_bv<G::kVEdges> v_;

  // The per-cell decoders and per-channel gates of the array, evaluated cell by cell.
  void decode() {
    for (unsigned cell = 0; cell < G::kCells; ++cell) {
      unsigned code = 0;
      for (unsigned b = 0; b < kCellCodeBits; ++b)
        if (plane[b].read().get_bit(static_cast<int>(cell)) != 0) code |= 1u << b;
      const int i = static_cast<int>(cell);
      hi_.set_bit(i, code_in(kClampHighCodes, code) ? sc_dt::Log_1 : sc_dt::Log_0);
      lo_.set_bit(i, code_in(kClampLowCodes, code) ? sc_dt::Log_1 : sc_dt::Log_0);
      neu_.set_bit(i, code_in(kNeumannCodes, code) ? sc_dt::Log_1 : sc_dt::Log_0);
    }
    for (unsigned y = 0; y < H; ++y) {
      for (unsigned x = 0; x <= W; ++x) {
        const bool left = x > 0 && neu_.get_bit(static_cast<int>(x - 1 + W * y)) != 0;
        const bool right = x < W && neu_.get_bit(static_cast<int>(x + W * y)) != 0;
        h_.set_bit(static_cast<int>(x + (W + 1) * y), (left || right) ? sc_dt::Log_0 : sc_dt::Log_1);
      }
    }
    for (unsigned y = 0; y <= H; ++y) {
      for (unsigned x = 0; x < W; ++x) {
        const bool up = y > 0 && neu_.get_bit(static_cast<int>(x + W * (y - 1))) != 0;
        const bool down = y < H && neu_.get_bit(static_cast<int>(x + W * y)) != 0;
        v_.set_bit(static_cast<int>(x + W * y), (up || down) ? sc_dt::Log_0 : sc_dt::Log_1);
      }
    }
    clamp_hi.write(hi_);
    clamp_lo.write(lo_);
    h_edge_en.write(h_);
    v_edge_en.write(v_);
  }

  void comb() {
    gate_next_.write(gate_we.read() ? GateCode(wdata.read().range(regmap::kGateDacBits - 1, 0))
                                    : gate_.read());
    clamp_next_.write(clamp_we.read() ? ClampCode(wdata.read().range(regmap::kClampDacBits - 1, 0))
                                      : clamp_.read());
    gate_dac.write(gate_.read());
    clamp_dac.write(clamp_.read());
  }

  void regs() {
    gate_.write(regmap::kGateDacReset);
    clamp_.write(regmap::kClampDacReset);
    wait();
    while (true) {
      load(gate_, gate_next_);
      load(clamp_, clamp_next_);
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
