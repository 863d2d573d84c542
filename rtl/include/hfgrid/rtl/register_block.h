// Register block: decodes the register map (hfgrid/rtl/register_map.h) with one address switch,
// holds the control registers of the chip (cell pointer, error and interrupt registers, the
// SETTLED flag), checks every access (docs/chip.md, "PSLVERR") and drives the blocks' command
// strobes. A strobe is high only in the cycle in which a transfer completes without error, so a
// rejected transfer changes nothing but ERROR, ERROR_ADDR and IRQ_STATUS.ERROR.
//
// Check order for one transfer (the first that applies is reported): ADDR, READ_ONLY, BUSY,
// RANGE, CODE, NO_GOAL / FIFO_EMPTY.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H, unsigned B>
class RegisterBlock : public sc_module {
 public:
  using G = Geometry<W, H>;
  using Addr = sc_uint<G::kNodeBits + 1>;
  using Node = sc_uint<G::kNodeBits>;
  using Code = sc_uint<B>;
  using Level = FifoLevel;
  using ErrorFlags = sc_uint<bits_for(regmap::error::kMask)>;
  using IrqFlags = sc_uint<bits_for(regmap::irq::kMask)>;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  // request from the APB slave
  sc_in<bool> req_sel{"req_sel"};
  sc_in<bool> req_write{"req_write"};
  sc_in<Word> req_addr{"req_addr"};
  sc_in<Word> req_wdata{"req_wdata"};
  sc_out<bool> rsp_ready{"rsp_ready"};
  sc_out<Word> rsp_rdata{"rsp_rdata"};
  sc_out<bool> rsp_err{"rsp_err"};
  // cell memory
  sc_out<Addr> cell_addr{"cell_addr"};
  sc_out<bool> cell_we{"cell_we"};
  sc_out<bool> cell_clear{"cell_clear"};
  sc_out<bool> cell_apply{"cell_apply"};
  sc_in<Word> cell_rdata{"cell_rdata"};
  sc_in<bool> has_goal{"has_goal"};
  sc_in<bool> cell_pending{"cell_pending"};
  // array control
  sc_out<bool> gate_we{"gate_we"};
  sc_out<bool> clamp_we{"clamp_we"};
  sc_in<sc_uint<regmap::kGateDacBits>> gate_dac{"gate_dac"};
  sc_in<sc_uint<regmap::kClampDacBits>> clamp_dac{"clamp_dac"};
  // settle timer
  sc_out<bool> cycles_we{"cycles_we"};
  sc_out<bool> settle_start{"settle_start"};
  sc_in<sc_uint<regmap::kSettleCycleBits>> settle_cycles{"settle_cycles"};
  sc_in<bool> settle_busy{"settle_busy"};
  sc_in<bool> settle_done{"settle_done"};
  // readout
  sc_out<bool> single_start{"single_start"};
  sc_out<bool> origin_we{"origin_we"};
  sc_out<bool> end_we{"end_we"};
  sc_out<bool> burst_start{"burst_start"};
  sc_out<bool> fifo_pop{"fifo_pop"};
  sc_out<bool> fifo_pop_pair{"fifo_pop_pair"};  ///< with fifo_pop: a FIFO_PACKED read pops two
  sc_in<bool> single_busy{"single_busy"};
  sc_in<bool> single_done{"single_done"};
  sc_in<Code> single_result{"single_result"};
  sc_in<bool> single_valid{"single_valid"};
  sc_in<Node> single_node{"single_node"};
  sc_in<bool> burst_active{"burst_active"};
  sc_in<bool> burst_done{"burst_done"};
  sc_in<Word> burst_origin{"burst_origin"};
  sc_in<Word> burst_end{"burst_end"};
  sc_in<Level> fifo_level{"fifo_level"};
  sc_in<Word> fifo_head{"fifo_head"};
  sc_in<Word> fifo_head2{"fifo_head2"};
  // descent unit
  sc_out<bool> desc_start{"desc_start"};
  sc_in<bool> desc_busy{"desc_busy"};
  sc_in<bool> desc_done{"desc_done"};
  sc_in<Node> desc_centre{"desc_centre"};
  sc_in<Word> desc_result{"desc_result"};
  sc_in<Word> desc_codes{"desc_codes"};
  // interrupt line (active high, level)
  sc_out<bool> irq{"irq"};

  SC_HAS_PROCESS(RegisterBlock);
  /// `lanes` SAR converters and a burst FIFO of `fifo_depth` entries (CAPS_READOUT).
  RegisterBlock(const sc_module_name& name, unsigned lanes, unsigned fifo_depth)
      : sc_module(name), lanes_(lanes), fifo_depth_(fifo_depth) {
    SC_METHOD(comb);
    sensitive << req_sel << req_write << req_addr << req_wdata << cell_rdata << has_goal << cell_pending
              << gate_dac << clamp_dac << settle_cycles << settle_busy << settle_done << single_busy
              << single_done << single_result << single_valid << single_node << burst_active << burst_done
              << burst_origin << burst_end << fifo_level << fifo_head << fifo_head2 << desc_busy << desc_done
              << desc_centre << desc_result << desc_codes << cell_addr_ << error_ << error_addr_
              << irq_enable_ << irq_status_ << settled_;
    SC_METHOD(outputs);
    sensitive << cell_addr_ << irq_enable_ << irq_status_;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, req_sel), trace_sig(tf, req_write), trace_sig(tf, req_addr), trace_sig(tf, req_wdata);
    trace_sig(tf, rsp_ready), trace_sig(tf, rsp_rdata), trace_sig(tf, rsp_err), trace_sig(tf, cell_addr);
    trace_sig(tf, cell_we), trace_sig(tf, cell_clear), trace_sig(tf, cell_apply), trace_sig(tf, settle_start),
        trace_sig(tf, single_start);
    trace_sig(tf, burst_start), trace_sig(tf, fifo_pop), trace_sig(tf, desc_start), trace_sig(tf, irq);
    trace_sig(tf, error_), trace_sig(tf, error_addr_), trace_sig(tf, irq_enable_), trace_sig(tf, irq_status_);
    trace_sig(tf, settled_);
  }

 private:
  const unsigned lanes_;
  const unsigned fifo_depth_;
  sc_signal<Addr> cell_addr_{"cell_addr_q"}, cell_addr_next_{"cell_addr_next"};
  sc_signal<ErrorFlags> error_{"error"}, error_next_{"error_next"};
  sc_signal<Word> error_addr_{"error_addr"}, error_addr_next_{"error_addr_next"};
  sc_signal<IrqFlags> irq_enable_{"irq_enable"}, irq_enable_next_{"irq_enable_next"};
  sc_signal<IrqFlags> irq_status_{"irq_status"}, irq_status_next_{"irq_status_next"};
  sc_signal<bool> settled_{"settled"}, settled_next_{"settled_next"};

  static constexpr std::uint32_t kCoordMask = (1u << regmap::rect::kCoordBits) - 1;

  static bool cell_word_valid(std::uint32_t word) {
    for (unsigned i = 0; i < regmap::kCellsPerWord; ++i) {
      const std::uint32_t nibble = (word >> (regmap::kCellFieldBits * i)) & 0xFu;
      if ((nibble >> kCellCodeBits) != 0 || !code_in(kValidCodes, nibble)) return false;
    }
    return true;
  }
  static bool rect_in_array(std::uint32_t word) {
    return ((word >> regmap::rect::kXLsb) & kCoordMask) < W &&
           ((word >> regmap::rect::kYLsb) & kCoordMask) < H;
  }
  static bool one_hot(std::uint32_t v) { return v != 0 && (v & (v - 1)) == 0; }

  std::uint32_t status_word(std::uint32_t error_flags) const {
    namespace st = regmap::status;
    const unsigned level = fifo_level.read().to_uint();
    const bool busy = settle_busy.read() || single_busy.read() || burst_active.read() || desc_busy.read();
    std::uint32_t s = 0;
    s |= busy ? st::kBusy : 0u;
    s |= settle_busy.read() ? st::kSettling : 0u;
    s |= settled_.read() ? st::kSettled : 0u;
    s |= single_busy.read() ? st::kAdcBusy : 0u;
    s |= burst_active.read() ? st::kBurstActive : 0u;
    s |= desc_busy.read() ? st::kDescentBusy : 0u;
    s |= has_goal.read() ? st::kGoalPresent : 0u;
    s |= error_flags != 0 ? st::kError : 0u;
    s |= level == 0 ? st::kFifoEmpty : 0u;
    s |= level == fifo_depth_ ? st::kFifoFull : 0u;
    s |= cell_pending.read() ? st::kPending : 0u;
    s |= level << st::kFifoLevelLsb;
    return s;
  }

  void comb() {
    namespace rm = regmap;
    namespace er = regmap::error;
    const bool sel = req_sel.read();
    const bool wr = req_write.read();
    const std::uint32_t addr = req_addr.read().to_uint();
    const std::uint32_t wd = req_wdata.read().to_uint();
    const bool busy = settle_busy.read() || single_busy.read() || burst_active.read() || desc_busy.read();
    const unsigned ptr = cell_addr_.read().to_uint();

    bool ready = true;
    std::uint32_t err = 0;  // the ERROR flag this transfer raises, 0 if none
    std::uint32_t rdata = 0;
    bool s_cell_we = false, s_clear = false, s_apply = false, s_gate = false, s_clamp = false,
         s_cycles = false;
    bool s_settle = false, s_single = false, s_origin = false, s_end = false, s_burst = false;
    bool s_pop = false, s_pair = false, s_desc = false;
    unsigned ptr_n = ptr;
    std::uint32_t error_n = error_.read().to_uint();
    std::uint32_t irq_en_n = irq_enable_.read().to_uint();
    std::uint32_t irq_st_n = irq_status_.read().to_uint();
    bool settled_n = settled_.read() || settle_done.read();

    if (sel) {
      switch (addr) {
        case rm::kId: wr ? err = er::kReadOnly : rdata = rm::kIdValue; break;
        case rm::kVersion: wr ? err = er::kReadOnly : rdata = rm::kVersionValue; break;
        case rm::kCapsArray:
          wr ? err = er::kReadOnly : rdata = (W << rm::caps::kWidthLsb) | (H << rm::caps::kHeightLsb);
          break;
        case rm::kCapsAdc:
          if (wr) {
            err = er::kReadOnly;
          } else {
            rdata = (B << rm::caps::kAdcBitsLsb) | (rm::kSampleCycles << rm::caps::kSampleCyclesLsb) |
                    ((fifo_depth_ < 255 ? fifo_depth_ : 255u) << rm::caps::kFifoDepthLsb) |
                    (rm::kCellsPerWord << rm::caps::kCellsPerWordLsb);
          }
          break;
        case rm::kCapsFeatures: wr ? err = er::kReadOnly : rdata = rm::caps::kFeaturesValue; break;
        case rm::kCapsReadout:
          wr ? err = er::kReadOnly
             : rdata = (lanes_ << rm::caps::kLanesLsb) | (fifo_depth_ << rm::caps::kReadoutDepthLsb);
          break;
        case rm::kCtrl:
          if (!wr || wd == 0) break;  // reads return 0; writing 0 is a no-op
          if (busy) {
            err = er::kBusy;
          } else if ((wd & ~rm::ctrl::kMask) != 0 || !one_hot(wd)) {
            err = er::kCode;
          } else if (wd == rm::ctrl::kClear) {
            s_clear = true;
          } else if (wd == rm::ctrl::kApply) {
            s_apply = true;
          } else if (wd == rm::ctrl::kSettle) {
            if (!has_goal.read()) {
              err = er::kNoGoal;
            } else {
              s_settle = true;
              s_apply = true;  // the settle starts with the array holding the shadow's map
            }
          } else {  // kBurst
            const std::uint32_t o = burst_origin.read().to_uint(), e = burst_end.read().to_uint();
            if (((o >> rm::rect::kXLsb) & kCoordMask) > ((e >> rm::rect::kXLsb) & kCoordMask) ||
                ((o >> rm::rect::kYLsb) & kCoordMask) > ((e >> rm::rect::kYLsb) & kCoordMask))
              err = er::kRange;
            else
              s_burst = true;
          }
          break;
        case rm::kStatus: wr ? err = er::kReadOnly : rdata = status_word(error_.read().to_uint()); break;
        case rm::kError:
          if (!wr)
            rdata = error_.read().to_uint();
          else if ((wd & ~er::kMask) != 0)
            err = er::kCode;
          else
            error_n &= ~wd;
          break;
        case rm::kErrorAddr: wr ? err = er::kReadOnly : rdata = error_addr_.read().to_uint(); break;
        case rm::kIrqEnable:
          if (!wr)
            rdata = irq_enable_.read().to_uint();
          else if ((wd & ~rm::irq::kMask) != 0)
            err = er::kCode;
          else
            irq_en_n = wd;
          break;
        case rm::kIrqStatus:
          if (!wr)
            rdata = irq_status_.read().to_uint();
          else if ((wd & ~rm::irq::kMask) != 0)
            err = er::kCode;
          else
            irq_st_n &= ~wd;
          break;
        case rm::kGateDac:
          if (!wr)
            rdata = gate_dac.read().to_uint();
          else if (busy)
            err = er::kBusy;
          else if (wd == 0 || wd >= (1u << rm::kGateDacBits))
            err = er::kCode;
          else
            s_gate = true;
          break;
        case rm::kClampDac:
          if (!wr)
            rdata = clamp_dac.read().to_uint();
          else if (busy)
            err = er::kBusy;
          else if (wd == 0 || wd >= (1u << rm::kClampDacBits))
            err = er::kCode;
          else
            s_clamp = true;
          break;
        case rm::kSettleCycles:
          if (!wr)
            rdata = settle_cycles.read().to_uint();
          else if (busy)
            err = er::kBusy;
          else if (wd == 0 || wd >= (1u << rm::kSettleCycleBits))
            err = er::kCode;
          else
            s_cycles = true;
          break;
        case rm::kCellAddr:
          if (!wr)
            rdata = ptr;
          else if (wd >= G::kCells)
            err = er::kRange;
          else
            ptr_n = wd;
          break;
        case rm::kCellData:
          // No BUSY check: a write reaches only the shadow memory (the next map may be written
          // while the array settles or is read).
          if (ptr + rm::kCellsPerWord > G::kCells) {
            err = er::kRange;
          } else if (wr && !cell_word_valid(wd)) {
            err = er::kCode;
          } else {
            if (wr)
              s_cell_we = true;
            else
              rdata = cell_rdata.read().to_uint();
            ptr_n = ptr + rm::kCellsPerWord;
          }
          break;
        case rm::kAdcNode:
          if (!wr)
            rdata = single_node.read().to_uint();
          else if (busy)
            err = er::kBusy;
          else if (wd >= G::kCells)
            err = er::kRange;
          else
            s_single = true;
          break;
        case rm::kAdcData:
          if (wr)
            err = er::kReadOnly;
          else if (single_busy.read())
            ready = false;  // wait states until the conversion is done
          else
            rdata = single_result.read().to_uint() | (single_valid.read() ? rm::adc_data::kValid : 0u);
          break;
        case rm::kBurstOrigin:
        case rm::kBurstEnd:
          if (!wr)
            rdata = (addr == rm::kBurstOrigin ? burst_origin : burst_end).read().to_uint();
          else if (busy)
            err = er::kBusy;
          else if (!rect_in_array(wd))
            err = er::kRange;
          else
            (addr == rm::kBurstOrigin ? s_origin : s_end) = true;
          break;
        case rm::kFifoData:
          if (wr) {
            err = er::kReadOnly;
          } else if (fifo_level.read() == 0) {
            if (burst_active.read())
              ready = false;  // wait states until the next result arrives
            else
              err = er::kFifoEmpty;
          } else {
            rdata = fifo_head.read().to_uint();
            s_pop = true;
          }
          break;
        case rm::kFifoPacked:
          // Two codes a read, the older in [15:0]. With one entry left it waits for the next while
          // the burst runs, and returns it alone (VALID1 = 0) once the burst is done.
          if (wr) {
            err = er::kReadOnly;
          } else if (fifo_level.read() == 0 && !burst_active.read()) {
            err = er::kFifoEmpty;
          } else if (fifo_level.read() < 2 && burst_active.read()) {
            ready = false;
          } else {
            namespace fp = rm::fifo_packed;
            const std::uint32_t code_mask = (1u << fp::kCodeBits) - 1;
            rdata = ((fifo_head.read().to_uint() >> rm::fifo_data::kCodeLsb) & code_mask) << fp::kCode0Lsb |
                    fp::kValid0;
            if (fifo_level.read() >= 2)
              rdata |= ((fifo_head2.read().to_uint() >> rm::fifo_data::kCodeLsb) & code_mask)
                           << fp::kCode1Lsb |
                       fp::kValid1;
            s_pop = true;
            s_pair = true;
          }
          break;
        case rm::kDescNode:
          if (!wr)
            rdata = desc_centre.read().to_uint();
          else if (busy)
            err = er::kBusy;
          else if (wd >= G::kCells)
            err = er::kRange;
          else
            s_desc = true;
          break;
        case rm::kDescResult:
        case rm::kDescCodes:
          if (wr)
            err = er::kReadOnly;
          else if (desc_busy.read())
            ready = false;  // wait states until the step is done
          else
            rdata = (addr == rm::kDescResult ? desc_result : desc_codes).read().to_uint();
          break;
        default: err = er::kAddr; break;  // unmapped or unaligned
      }
    }
    if (err != 0) {  // a rejected transfer: no strobe, no pointer move, no register change
      s_cell_we = s_clear = s_apply = s_gate = s_clamp = s_cycles = s_settle = false;
      s_single = s_origin = s_end = s_burst = s_pop = s_pair = s_desc = false;
      ptr_n = ptr;
      error_n = error_.read().to_uint() | err;
      irq_en_n = irq_enable_.read().to_uint();
      irq_st_n = irq_status_.read().to_uint() | rm::irq::kError;
    }
    if (!ready) rdata = 0;
    // A change of the array's configuration (or a new settle) ends SETTLED; shadow writes do not.
    if (s_clear || (s_apply && cell_pending.read()) || s_gate || s_clamp || s_settle) settled_n = false;
    // Events are applied after the W1C clear: an event in the clearing cycle is not lost.
    irq_st_n |=
        (settle_done.read() ? rm::irq::kSettled : 0u) | (single_done.read() ? rm::irq::kAdcDone : 0u) |
        (burst_done.read() ? rm::irq::kBurstDone : 0u) | (desc_done.read() ? rm::irq::kDescentDone : 0u);

    const bool commit = sel && ready;
    rsp_ready.write(ready);
    rsp_rdata.write(rdata);
    rsp_err.write(err != 0);
    cell_we.write(commit && s_cell_we);
    cell_clear.write(commit && s_clear);
    cell_apply.write(commit && s_apply);
    gate_we.write(commit && s_gate);
    clamp_we.write(commit && s_clamp);
    cycles_we.write(commit && s_cycles);
    settle_start.write(commit && s_settle);
    single_start.write(commit && s_single);
    origin_we.write(commit && s_origin);
    end_we.write(commit && s_end);
    burst_start.write(commit && s_burst);
    fifo_pop.write(commit && s_pop);
    fifo_pop_pair.write(commit && s_pair);
    desc_start.write(commit && s_desc);
    cell_addr_next_.write(Addr(commit ? ptr_n : ptr));
    error_next_.write(ErrorFlags(error_n));
    error_addr_next_.write(err != 0 ? Word(addr) : error_addr_.read());
    irq_enable_next_.write(IrqFlags(commit ? irq_en_n : irq_enable_.read().to_uint()));
    irq_status_next_.write(IrqFlags(irq_st_n));
    settled_next_.write(settled_n);
  }

  void outputs() {
    cell_addr.write(cell_addr_.read());
    irq.write((irq_status_.read() & irq_enable_.read()) != 0);
  }

  void regs() {
    cell_addr_.write(0), error_.write(0), error_addr_.write(0), irq_enable_.write(0), irq_status_.write(0);
    settled_.write(false);
    wait();
    while (true) {
      load(cell_addr_, cell_addr_next_);
      load(error_, error_next_);
      load(error_addr_, error_addr_next_);
      load(irq_enable_, irq_enable_next_);
      load(irq_status_, irq_status_next_);
      load(settled_, settled_next_);
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
