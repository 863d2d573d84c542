// Readout engine: single-node conversions, burst readout of a rectangle through a FIFO, and the
// ADC request multiplexer (single, burst, descent unit; the register block admits one at a time).
//
// Burst: nodes (x, y) with x0 <= x <= x1, y0 <= y <= y1 in raster order (x fastest, as the
// linear index x + W * y), one conversion at a time; every result enters the FIFO as
// NODE << 16 | CODE. A conversion is only issued while the FIFO has room for its result
// (entries + conversions in flight < depth), so the FIFO never overflows: a slow host stalls
// the burst, not the data. The next conversion is issued in the cycle in which the previous
// one is done, so a burst converts one node every kSampleCycles + B + 1 cycles while the FIFO
// has room.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H, unsigned B>
class Readout : public sc_module {
 public:
  using G = Geometry<W, H>;
  using Node = sc_uint<G::kNodeBits>;
  using Code = sc_uint<B>;
  using Coord = sc_uint<regmap::rect::kCoordBits>;
  static constexpr unsigned kDepth = regmap::kFifoDepth;
  static constexpr unsigned kPtrBits = bits_for(kDepth - 1);
  using Ptr = sc_uint<kPtrBits>;
  using Level = sc_uint<kPtrBits + 1>;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<Word> wdata{"wdata"};
  sc_in<bool> single_start{"single_start"};  ///< ADC_NODE write: node in wdata
  sc_in<bool> origin_we{"origin_we"};
  sc_in<bool> end_we{"end_we"};
  sc_in<bool> burst_start{"burst_start"};
  sc_in<bool> fifo_pop{"fifo_pop"};
  sc_in<bool> desc_conv_start{"desc_conv_start"};
  sc_in<Node> desc_conv_node{"desc_conv_node"};
  sc_in<bool> adc_done{"adc_done"};
  sc_in<Code> adc_result{"adc_result"};
  sc_in<bool> adc_busy{"adc_busy"};

  sc_out<bool> adc_start{"adc_start"};
  sc_out<Node> adc_node{"adc_node"};
  sc_out<bool> single_busy{"single_busy"};
  sc_out<bool> single_done{"single_done"};
  sc_out<Code> single_result{"single_result"};
  sc_out<bool> single_valid{"single_valid"};
  sc_out<Node> single_node{"single_node"};
  sc_out<bool> burst_active{"burst_active"};
  sc_out<bool> burst_done{"burst_done"};
  sc_out<Word> origin{"origin"};
  sc_out<Word> end{"end"};
  sc_out<Level> fifo_level{"fifo_level"};
  sc_out<Word> fifo_head{"fifo_head"};

  SC_HAS_PROCESS(Readout);
  explicit Readout(const sc_module_name& name) : sc_module(name) {
    SC_METHOD(comb);
    sensitive << wdata << single_start << origin_we << end_we << burst_start << fifo_pop << desc_conv_start
              << desc_conv_node << adc_done << adc_result << adc_busy << single_busy_ << single_valid_
              << single_result_ << single_node_ << ox_ << oy_ << ex_ << ey_ << cx_ << cy_ << active_
              << inflight_ << last_issued_ << inflight_node_ << wr_ << rd_ << level_;
    SC_METHOD(outputs);
    sensitive << single_busy_ << single_valid_ << single_result_ << single_node_ << ox_ << oy_ << ex_ << ey_
              << active_ << level_ << rd_;
    for (auto& m : mem_) sensitive << m;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, single_start), trace_sig(tf, burst_start), trace_sig(tf, fifo_pop);
    trace_sig(tf, desc_conv_start), trace_sig(tf, adc_start), trace_sig(tf, adc_node);
    trace_sig(tf, single_busy), trace_sig(tf, single_done), trace_sig(tf, single_result);
    trace_sig(tf, burst_active), trace_sig(tf, burst_done), trace_sig(tf, fifo_level),
        trace_sig(tf, fifo_head);
    trace_sig(tf, cx_), trace_sig(tf, cy_), trace_sig(tf, inflight_), trace_sig(tf, last_issued_);
  }

 private:
  sc_signal<bool> single_busy_{"single_busy_q"}, single_busy_next_{"single_busy_next"};
  sc_signal<bool> single_valid_{"single_valid_q"}, single_valid_next_{"single_valid_next"};
  sc_signal<Code> single_result_{"single_result_q"}, single_result_next_{"single_result_next"};
  sc_signal<Node> single_node_{"single_node_q"}, single_node_next_{"single_node_next"};
  sc_signal<Coord> ox_{"ox"}, ox_next_{"ox_next"}, oy_{"oy"}, oy_next_{"oy_next"};
  sc_signal<Coord> ex_{"ex"}, ex_next_{"ex_next"}, ey_{"ey"}, ey_next_{"ey_next"};
  sc_signal<Coord> cx_{"cx"}, cx_next_{"cx_next"}, cy_{"cy"}, cy_next_{"cy_next"};
  sc_signal<bool> active_{"active"}, active_next_{"active_next"};
  sc_signal<bool> inflight_{"inflight"}, inflight_next_{"inflight_next"};
  sc_signal<bool> last_issued_{"last_issued"}, last_issued_next_{"last_issued_next"};
  sc_signal<Node> inflight_node_{"inflight_node"}, inflight_node_next_{"inflight_node_next"};
  sc_signal<Ptr> wr_{"wr"}, wr_next_{"wr_next"}, rd_{"rd"}, rd_next_{"rd_next"};
  sc_signal<Level> level_{"level"}, level_next_{"level_next"};
  sc_signal<bool> push_{"push"};
  sc_signal<Word> push_data_{"push_data"};
  sc_vector<sc_signal<Word>> mem_{"fifo_mem", kDepth};

  static Word pack_rect(const Coord& x, const Coord& y) {
    Word w = 0;
    w.range(regmap::rect::kXLsb + regmap::rect::kCoordBits - 1, regmap::rect::kXLsb) = x;
    w.range(regmap::rect::kYLsb + regmap::rect::kCoordBits - 1, regmap::rect::kYLsb) = y;
    return w;
  }

  void comb() {
    const Word wd = wdata.read();
    bool sbusy = single_busy_.read();
    bool svalid = single_valid_.read();
    Code sres = single_result_.read();
    Node snode = single_node_.read();
    Coord ox = ox_.read(), oy = oy_.read(), ex = ex_.read(), ey = ey_.read();
    Coord cx = cx_.read(), cy = cy_.read();
    bool active = active_.read(), inflight = inflight_.read(), last = last_issued_.read();
    Node inode = inflight_node_.read();
    Ptr wr = wr_.read(), rd = rd_.read();
    Level level = level_.read();
    bool start = false, sdone = false, bdone = false, push = false;
    Node start_node = 0;
    Word pdata = 0;

    // single conversion
    if (single_start.read()) {
      sbusy = true;
      snode = Node(wd.range(G::kNodeBits - 1, 0));
      start = true;
      start_node = snode;
    }
    if (adc_done.read() && single_busy_.read()) {
      sres = adc_result.read();
      svalid = true;
      sbusy = false;
      sdone = true;
    }
    // descent unit conversion
    if (desc_conv_start.read()) {
      start = true;
      start_node = desc_conv_node.read();
    }
    // rectangle registers
    if (origin_we.read()) {
      ox = wd.range(regmap::rect::kXLsb + regmap::rect::kCoordBits - 1, regmap::rect::kXLsb);
      oy = wd.range(regmap::rect::kYLsb + regmap::rect::kCoordBits - 1, regmap::rect::kYLsb);
    }
    if (end_we.read()) {
      ex = wd.range(regmap::rect::kXLsb + regmap::rect::kCoordBits - 1, regmap::rect::kXLsb);
      ey = wd.range(regmap::rect::kYLsb + regmap::rect::kCoordBits - 1, regmap::rect::kYLsb);
    }
    // burst engine and FIFO
    if (burst_start.read()) {
      active = true;
      cx = ox_.read();
      cy = oy_.read();
      inflight = false;
      last = false;
      wr = 0;
      rd = 0;
      level = 0;
    } else {
      const bool pop = fifo_pop.read() && level_.read() != 0;
      if (adc_done.read() && inflight_.read()) {
        push = true;
        pdata.range(regmap::fifo_data::kCodeLsb + B - 1, regmap::fifo_data::kCodeLsb) = adc_result.read();
        pdata.range(regmap::fifo_data::kNodeLsb + G::kNodeBits - 1, regmap::fifo_data::kNodeLsb) =
            inflight_node_.read();
        wr = Ptr(wr_.read() + 1);
        inflight = false;
        if (last_issued_.read()) {
          active = false;
          bdone = true;
        }
      }
      const unsigned occupancy = level_.read().to_uint() + (inflight_.read() ? 1u : 0u);
      const bool issue = active_.read() && !last_issued_.read() && (!inflight_.read() || adc_done.read()) &&
                         !adc_busy.read() && occupancy < kDepth;
      if (issue) {
        start = true;
        start_node = Node(cx_.read().to_uint() + W * cy_.read().to_uint());
        inflight = true;
        inode = start_node;
        last = cx_.read() == ex_.read() && cy_.read() == ey_.read();
        if (cx_.read() == ex_.read()) {
          cx = ox_.read();
          cy = Coord(cy_.read() + 1);
        } else {
          cx = Coord(cx_.read() + 1);
        }
      }
      if (pop) rd = Ptr(rd_.read() + 1);
      level = Level(level_.read().to_uint() + (push ? 1u : 0u) - (pop ? 1u : 0u));
    }

    adc_start.write(start);
    adc_node.write(start_node);
    single_done.write(sdone);
    burst_done.write(bdone);
    single_busy_next_.write(sbusy);
    single_valid_next_.write(svalid);
    single_result_next_.write(sres);
    single_node_next_.write(snode);
    ox_next_.write(ox), oy_next_.write(oy), ex_next_.write(ex), ey_next_.write(ey);
    cx_next_.write(cx), cy_next_.write(cy);
    active_next_.write(active);
    inflight_next_.write(inflight);
    last_issued_next_.write(last);
    inflight_node_next_.write(inode);
    wr_next_.write(wr), rd_next_.write(rd), level_next_.write(level);
    push_.write(push);
    push_data_.write(pdata);
  }

  void outputs() {
    single_busy.write(single_busy_.read());
    single_valid.write(single_valid_.read());
    single_result.write(single_result_.read());
    single_node.write(single_node_.read());
    burst_active.write(active_.read());
    origin.write(pack_rect(ox_.read(), oy_.read()));
    end.write(pack_rect(ex_.read(), ey_.read()));
    fifo_level.write(level_.read());
    fifo_head.write(mem_[rd_.read().to_uint()].read());
  }

  void regs() {
    single_busy_.write(false), single_valid_.write(false), single_result_.write(0), single_node_.write(0);
    ox_.write(0), oy_.write(0), ex_.write(W - 1), ey_.write(H - 1), cx_.write(0), cy_.write(0);
    active_.write(false), inflight_.write(false), last_issued_.write(false), inflight_node_.write(0);
    wr_.write(0), rd_.write(0), level_.write(0);
    for (auto& m : mem_) m.write(0);
    wait();
    while (true) {
      load(single_busy_, single_busy_next_);
      load(single_valid_, single_valid_next_);
      load(single_result_, single_result_next_);
      load(single_node_, single_node_next_);
      load(ox_, ox_next_), load(oy_, oy_next_);
      load(ex_, ex_next_), load(ey_, ey_next_);
      load(cx_, cx_next_), load(cy_, cy_next_);
      load(active_, active_next_);
      load(inflight_, inflight_next_);
      load(last_issued_, last_issued_next_);
      load(inflight_node_, inflight_node_next_);
      load(wr_, wr_next_), load(rd_, rd_next_), load(level_, level_next_);
      if (push_.read()) mem_[wr_.read().to_uint()].write(push_data_.read());  // FIFO memory write port
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
