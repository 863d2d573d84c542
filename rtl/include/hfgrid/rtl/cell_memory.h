// Cell-configuration memory, double-buffered: one kind code per cell (hfgrid/core/cell_kind.h).
//
// The shadow memory is what CELL_DATA writes and reads: W * H / 8 words of 8 nibbles (bits [2:0]
// of nibble i the code of cell 8k + i, bit 3 zero), the usual inferred RAM. The array memory is
// what the array sees: kCellCodeBits bit planes of W * H latches each, so that every cell's code
// reaches its clamps and channel gates in parallel (the per-grid-point bits of Connolly & Grupen
// 1993 §2). `apply` copies the shadow into the array latches in one cycle (a load strobe to
// every cell's second latch, as in double-buffered configuration registers): writing a map costs
// the array one reconfiguration however many words it takes, and the array never passes through
// the half-written maps in between (docs/chip.md, "Programming model"). The border ring is not
// stored: it is hard-wired to V_high.
//
// Port A (CELL_DATA, through the register block): kCellsPerWord consecutive cells from `addr`
// (any cell index, not only word-aligned ones); reads are combinational, writes happen on the
// clock edge with `we` and touch at most two shadow words. `clear` makes every cell free in the
// shadow and in the array in one cycle. Port B (`probe_addr`): the array code of one cell,
// combinational, for the descent unit. `has_goal`: the shadow holds a goal cell (a counter kept
// per write, so no scan of the memory); `pending`: the shadow was written since the last apply.
// A write or an apply costs the simulation O(1) and O(W * H / 32) word operations respectively,
// never a loop over the cells.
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
  static constexpr unsigned kWords = G::kCells / regmap::kCellsPerWord;  ///< shadow words
  static constexpr unsigned kPlaneWords = (G::kCells + 31) / 32;         ///< 32-bit words of a plane

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<bool> we{"we"};
  sc_in<bool> clear{"clear"};
  sc_in<bool> apply{"apply"};
  sc_in<Addr> addr{"addr"};
  sc_in<Word> wdata{"wdata"};
  sc_out<Word> rdata{"rdata"};
  sc_in<Node> probe_addr{"probe_addr"};
  sc_out<Code> probe_code{"probe_code"};
  sc_out<bool> has_goal{"has_goal"};
  sc_out<bool> pending{"pending"};
  sc_vector<sc_out<Plane>> plane{"plane", kCellCodeBits};  ///< bit b of every array cell's code

  SC_HAS_PROCESS(CellMemory);
  explicit CellMemory(const sc_module_name& name) : sc_module(name) {
    SC_METHOD(read_ports);
    sensitive << addr << probe_addr << epoch_;
    for (auto& p : plane) sensitive << p;
    SC_METHOD(outputs);
    sensitive << goals_ << pending_;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, we), trace_sig(tf, clear), trace_sig(tf, apply), trace_sig(tf, addr), trace_sig(tf, wdata);
    trace_sig(tf, rdata), trace_sig(tf, probe_addr), trace_sig(tf, probe_code), trace_sig(tf, has_goal);
    trace_sig(tf, pending);
    trace_vec(tf, plane);
  }

 private:
  using Count = sc_uint<G::kNodeBits + 1>;  // can hold W * H goals

  Word shadow_[kWords];             // the shadow RAM, written in regs() only
  Plane scratch_[kCellCodeBits];    // apply's working copy of the planes (allocated at elaboration)
  sc_signal<bool> epoch_{"epoch"};  // toggles when the shadow RAM changes: re-reads port A
  sc_signal<Count> goals_{"goals"};
  sc_signal<bool> pending_{"pending_q"};

  static bool is_goal(unsigned nibble) { return code_in(kGoalCodes, nibble & ((1u << kCellCodeBits) - 1)); }

  // The 8 nibbles from cell `base` (word q = base / 8, nibble r = base % 8): the top 8 - r
  // nibbles of word q and the low r nibbles of word q + 1.
  unsigned shadow_window(unsigned base) const {
    const unsigned q = base / regmap::kCellsPerWord, r = base % regmap::kCellsPerWord;
    if (q >= kWords) return 0;
    unsigned window = shadow_[q].to_uint() >> (regmap::kCellFieldBits * r);
    if (r != 0 && q + 1 < kWords)
      window |= shadow_[q + 1].to_uint() << (regmap::kCellFieldBits * (regmap::kCellsPerWord - r));
    return window;
  }

  void read_ports() {
    rdata.write(Word(shadow_window(addr.read().to_uint())));
    const unsigned p = probe_addr.read().to_uint();
    unsigned code = kFreeCode;
    if (p < G::kCells) {
      code = 0;
      for (unsigned b = 0; b < kCellCodeBits; ++b)
        if (plane[b].read().get_bit(static_cast<int>(p)) != 0) code |= 1u << b;
    }
    probe_code.write(code);
  }

  void outputs() {
    has_goal.write(goals_.read() != 0);
    pending.write(pending_.read());
  }

  // Writes cell `cell`'s nibble into the shadow RAM; returns the goal-count change (-1, 0, +1).
  int write_cell(unsigned cell, unsigned nibble) {
    const unsigned q = cell / regmap::kCellsPerWord,
                   shift = regmap::kCellFieldBits * (cell % regmap::kCellsPerWord);
    const unsigned word = shadow_[q].to_uint();
    const unsigned old = (word >> shift) & 0xFu;
    shadow_[q] = (word & ~(0xFu << shift)) | (nibble << shift);
    return (is_goal(nibble) ? 1 : 0) - (is_goal(old) ? 1 : 0);
  }

  // The array latches load the shadow: plane word j holds cells 32j..32j+31, from shadow words
  // 4j..4j+3 (bit b of every nibble).
  void load_planes() {
    for (unsigned j = 0; j < kPlaneWords; ++j) {
      unsigned bits[kCellCodeBits] = {};
      for (unsigned k = 0; k < 4 && 4 * j + k < kWords; ++k) {
        const unsigned word = shadow_[4 * j + k].to_uint();
        for (unsigned i = 0; i < regmap::kCellsPerWord; ++i)
          for (unsigned b = 0; b < kCellCodeBits; ++b)
            bits[b] |= ((word >> (regmap::kCellFieldBits * i + b)) & 1u) << (regmap::kCellsPerWord * k + i);
      }
      for (unsigned b = 0; b < kCellCodeBits; ++b) scratch_[b].set_word(static_cast<int>(j), bits[b]);
    }
    for (unsigned b = 0; b < kCellCodeBits; ++b) plane[b].write(scratch_[b]);
  }

  void clear_all() {
    for (unsigned q = 0; q < kWords; ++q) shadow_[q] = 0;
    for (unsigned b = 0; b < kCellCodeBits; ++b) {
      scratch_[b] = 0;
      plane[b].write(scratch_[b]);
    }
    goals_.write(0);
    pending_.write(false);
    epoch_.write(!epoch_.read());
  }

  void regs() {
    clear_all();
    wait();
    while (true) {
      if (clear.read()) {
        clear_all();
      } else if (we.read()) {
        const unsigned base = addr.read().to_uint();
        const unsigned word = wdata.read().to_uint();
        int delta = 0;
        for (unsigned i = 0; i < regmap::kCellsPerWord; ++i)
          if (base + i < G::kCells)
            delta += write_cell(base + i, (word >> (regmap::kCellFieldBits * i)) & 0xFu);
        goals_.write(Count(static_cast<unsigned>(static_cast<int>(goals_.read().to_uint()) + delta)));
        pending_.write(true);
        epoch_.write(!epoch_.read());
      } else if (apply.read()) {
        if (pending_.read()) load_planes();
        pending_.write(false);
      }
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
