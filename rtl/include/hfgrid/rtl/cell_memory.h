// Cell-configuration memory: one kind code per cell (hfgrid/core/cell_kind.h), stored as
// kCellCodeBits bit planes of W * H latches each, so that every cell's code reaches the array
// (its clamps and channel gates) in parallel, as the per-grid-point bits of Connolly & Grupen
// 1993 §2. The border ring is not stored: it is hard-wired to V_high.
//
// Port A (CELL_DATA, through the register block): kCellsPerWord consecutive cells from `addr`,
// one nibble each (bits [2:0] the code, bit 3 zero); reads are combinational, writes happen on
// the clock edge with `we`. `clear` makes every cell free (code 0) in one cycle.
// Port B (`probe_addr`): the code of one cell, combinational, for the descent unit.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H>
class CellMemory : public sc_module {
 public:
  using G = Geometry<W, H>;
  using Plane = sc_bv<G::kCells>;
  using Addr = sc_uint<G::kNodeBits + 1>;  // can hold W * H (the pointer past the last cell)
  using Node = sc_uint<G::kNodeBits>;
  using Code = sc_uint<kCellCodeBits>;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<bool> we{"we"};
  sc_in<bool> clear{"clear"};
  sc_in<Addr> addr{"addr"};
  sc_in<Word> wdata{"wdata"};
  sc_out<Word> rdata{"rdata"};
  sc_in<Node> probe_addr{"probe_addr"};
  sc_out<Code> probe_code{"probe_code"};
  sc_out<bool> has_goal{"has_goal"};
  sc_vector<sc_out<Plane>> plane{"plane", kCellCodeBits};  ///< bit b of every cell's code

  SC_HAS_PROCESS(CellMemory);
  explicit CellMemory(const sc_module_name& name) : sc_module(name) {
    SC_METHOD(read_ports);
    sensitive << addr << probe_addr;
    for (auto& p : plane) sensitive << p;
    SC_METHOD(goal_detect);
    for (auto& p : plane) sensitive << p;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, we), trace_sig(tf, clear), trace_sig(tf, addr), trace_sig(tf, wdata);
    trace_sig(tf, rdata), trace_sig(tf, probe_addr), trace_sig(tf, probe_code), trace_sig(tf, has_goal);
    trace_vec(tf, plane);
  }

 private:
  Plane scratch_[kCellCodeBits];  // write-port working copy (allocated at elaboration)

  unsigned code_at(unsigned cell) const {
    unsigned code = 0;
    for (unsigned b = 0; b < kCellCodeBits; ++b)
      if (plane[b].read().get_bit(static_cast<int>(cell)) != 0) code |= 1u << b;
    return code;
  }

  void read_ports() {
    const unsigned base = addr.read().to_uint();
    Word word = 0;
    for (unsigned i = 0; i < regmap::kCellsPerWord; ++i) {
      if (base + i < G::kCells)
        word.range(regmap::kCellFieldBits * i + kCellCodeBits - 1, regmap::kCellFieldBits * i) =
            code_at(base + i);
    }
    rdata.write(word);
    const unsigned p = probe_addr.read().to_uint();
    probe_code.write(p < G::kCells ? code_at(p) : kFreeCode);
  }

  void goal_detect() {
    bool any = false;
    for (unsigned cell = 0; cell < G::kCells; ++cell) any = any || code_in(kGoalCodes, code_at(cell));
    has_goal.write(any);
  }

  // The memory array: written on the clock edge when enabled (the usual inferred-RAM form; the
  // write data and enables come from the register block's combinational decode).
  void regs() {
    for (unsigned b = 0; b < kCellCodeBits; ++b) {
      scratch_[b] = 0;
      plane[b].write(scratch_[b]);
    }
    wait();
    while (true) {
      if (clear.read()) {
        for (unsigned b = 0; b < kCellCodeBits; ++b) {
          scratch_[b] = 0;
          plane[b].write(scratch_[b]);
        }
      } else if (we.read()) {
        const unsigned base = addr.read().to_uint();
        const Word word = wdata.read();
        for (unsigned b = 0; b < kCellCodeBits; ++b) scratch_[b] = plane[b].read();
        for (unsigned i = 0; i < regmap::kCellsPerWord; ++i) {
          if (base + i >= G::kCells) break;
          for (unsigned b = 0; b < kCellCodeBits; ++b)
            scratch_[b].set_bit(static_cast<int>(base + i),
                                word[regmap::kCellFieldBits * i + b] ? sc_dt::Log_1 : sc_dt::Log_0);
        }
        for (unsigned b = 0; b < kCellCodeBits; ++b) plane[b].write(scratch_[b]);
      }
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
