// Readout engine: single-node conversions, burst readout of a rectangle through a FIFO, and the
// request multiplexer in front of the K SAR converters (single, burst, descent unit; the
// register block admits one at a time).
//
// Converters (lanes): K, fixed when the chip is built (a constructor argument, an elaboration
// constant; K divides W). Converter j serves the columns x with x mod K == j
// (regmap::adc_lane), as the column-parallel converters of an image sensor do: its multiplexer
// reaches H * W / K nodes. A single conversion and the descent unit's conversions use the one
// converter of their node; a burst converts up to K nodes at once.
//
// Burst: nodes (x, y) with x0 <= x <= x1, y0 <= y <= y1 in raster order (x fastest, as the
// linear index x + W * y). A round converts the next min(K, x1 - x + 1) nodes of the present
// row together (consecutive x are on distinct converters), and all of its results enter the
// FIFO in the cycle they are done, in raster order, each as NODE << 16 | CODE. A round is only
// issued while the FIFO has room for its results (entries + results in flight + the round's
// nodes <= depth D), so the FIFO never overflows: a slow host stalls the burst, not the data.
// The next round is issued in the cycle in which the previous one is done, so a burst converts
// K nodes every kSampleCycles + B + 1 cycles while the FIFO has room. D = regmap::fifo_depth(K)
// holds two rounds, so the host reads one while the next is converted.
//
// The FIFO has two read ports: FIFO_DATA pops one entry, FIFO_PACKED pops two (fifo_pop_pair;
// one when only one is there).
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
  using Lane = sc_uint<regmap::caps::kLanesBits>;
  using Ptr = sc_uint<regmap::status::kFifoLevelBits>;
  using Level = FifoLevel;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<Word> wdata{"wdata"};
  sc_in<bool> single_start{"single_start"};  ///< ADC_NODE write: node in wdata
  sc_in<bool> origin_we{"origin_we"};
  sc_in<bool> end_we{"end_we"};
  sc_in<bool> burst_start{"burst_start"};
  sc_in<bool> fifo_pop{"fifo_pop"};
  sc_in<bool> fifo_pop_pair{"fifo_pop_pair"};  ///< with fifo_pop: pop two entries (if there)
  sc_in<bool> desc_conv_start{"desc_conv_start"};
  sc_in<Node> desc_conv_node{"desc_conv_node"};
  // the converters, one element per lane
  sc_vector<sc_in<bool>> lane_done{"lane_done"};
  sc_vector<sc_in<Code>> lane_result{"lane_result"};
  sc_vector<sc_in<bool>> lane_busy{"lane_busy"};
  sc_vector<sc_out<bool>> lane_start{"lane_start"};
  sc_vector<sc_out<Node>> lane_node{"lane_node"};

  sc_out<bool> serial_done{"serial_done"};      ///< the single or descent conversion is done
  sc_out<Code> serial_result{"serial_result"};  ///< its code (valid with serial_done)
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
  sc_out<Word> fifo_head{"fifo_head"};    ///< the oldest entry
  sc_out<Word> fifo_head2{"fifo_head2"};  ///< the entry after it

  SC_HAS_PROCESS(Readout);
  /// `lanes` converters (1..regmap::kMaxAdcLanes, dividing W); the FIFO holds
  /// regmap::fifo_depth(lanes) entries.
  Readout(const sc_module_name& name, unsigned lanes)
      : sc_module(name), lanes_(lanes), depth_(regmap::fifo_depth(lanes)) {
    lane_done.init(lanes), lane_result.init(lanes), lane_busy.init(lanes);
    lane_start.init(lanes), lane_node.init(lanes);
    push_data_.init(lanes);
    mem_.init(depth_);
    SC_METHOD(comb);
    sensitive << wdata << single_start << origin_we << end_we << burst_start << fifo_pop << fifo_pop_pair
              << desc_conv_start << desc_conv_node << single_busy_ << single_valid_ << single_result_
              << single_node_ << serial_inflight_ << serial_lane_ << ox_ << oy_ << ex_ << ey_ << cx_ << cy_
              << active_ << inflight_ << last_issued_ << round_node_ << round_n_ << round_lane_ << wr_ << rd_
              << level_;
    for (unsigned j = 0; j < lanes; ++j) sensitive << lane_done[j] << lane_result[j] << lane_busy[j];
    SC_METHOD(outputs);
    sensitive << single_busy_ << single_valid_ << single_result_ << single_node_ << ox_ << oy_ << ex_ << ey_
              << active_ << level_ << rd_;
    for (auto& m : mem_) sensitive << m;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  unsigned lanes() const { return lanes_; }
  unsigned depth() const { return depth_; }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, single_start), trace_sig(tf, burst_start), trace_sig(tf, fifo_pop);
    trace_sig(tf, fifo_pop_pair), trace_sig(tf, desc_conv_start), trace_vec(tf, lane_start);
    trace_vec(tf, lane_node), trace_sig(tf, single_busy), trace_sig(tf, single_done);
    trace_sig(tf, single_result), trace_sig(tf, burst_active), trace_sig(tf, burst_done);
    trace_sig(tf, fifo_level), trace_sig(tf, fifo_head);
    trace_sig(tf, cx_), trace_sig(tf, cy_), trace_sig(tf, inflight_), trace_sig(tf, last_issued_);
    trace_sig(tf, round_n_);
  }

 private:
  const unsigned lanes_;
  const unsigned depth_;  // a whole number of rounds (regmap::fifo_depth)

  sc_signal<bool> single_busy_{"single_busy_q"}, single_busy_next_{"single_busy_next"};
  sc_signal<bool> single_valid_{"single_valid_q"}, single_valid_next_{"single_valid_next"};
  sc_signal<Code> single_result_{"single_result_q"}, single_result_next_{"single_result_next"};
  sc_signal<Node> single_node_{"single_node_q"}, single_node_next_{"single_node_next"};
  sc_signal<bool> serial_inflight_{"serial_inflight"}, serial_inflight_next_{"serial_inflight_next"};
  sc_signal<Lane> serial_lane_{"serial_lane"}, serial_lane_next_{"serial_lane_next"};
  sc_signal<Coord> ox_{"ox"}, ox_next_{"ox_next"}, oy_{"oy"}, oy_next_{"oy_next"};
  sc_signal<Coord> ex_{"ex"}, ex_next_{"ex_next"}, ey_{"ey"}, ey_next_{"ey_next"};
  sc_signal<Coord> cx_{"cx"}, cx_next_{"cx_next"}, cy_{"cy"}, cy_next_{"cy_next"};
  sc_signal<bool> active_{"active"}, active_next_{"active_next"};
  sc_signal<bool> inflight_{"inflight"}, inflight_next_{"inflight_next"};  // a round is converting
  sc_signal<bool> last_issued_{"last_issued"}, last_issued_next_{"last_issued_next"};
  sc_signal<Node> round_node_{"round_node"}, round_node_next_{"round_node_next"};  // its first node
  sc_signal<Lane> round_n_{"round_n"}, round_n_next_{"round_n_next"};              // its nodes
  sc_signal<Lane> round_lane_{"round_lane"}, round_lane_next_{"round_lane_next"};  // first node's lane
  sc_signal<Ptr> wr_{"wr"}, wr_next_{"wr_next"}, rd_{"rd"}, rd_next_{"rd_next"};
  sc_signal<Level> level_{"level"}, level_next_{"level_next"};
  sc_signal<Lane> push_n_{"push_n"};
  sc_vector<sc_signal<Word>> push_data_{"push_data"};
  sc_vector<sc_signal<Word>> mem_{"fifo_mem"};

  static Word pack_rect(const Coord& x, const Coord& y) {
    Word w = 0;
    w.range(regmap::rect::kXLsb + regmap::rect::kCoordBits - 1, regmap::rect::kXLsb) = x;
    w.range(regmap::rect::kYLsb + regmap::rect::kCoordBits - 1, regmap::rect::kYLsb) = y;
    return w;
  }
  unsigned lane_of_x(unsigned x) const { return regmap::adc_lane(x, lanes_); }
  unsigned lane_of(const Node& node) const { return lane_of_x(node.to_uint() % W); }
  /// A FIFO pointer moved on by at most depth_ entries, wrapped into [0, depth_).
  unsigned wrap(unsigned ptr) const { return ptr >= depth_ ? ptr - depth_ : ptr; }

  void comb() {
    const Word wd = wdata.read();
    bool sbusy = single_busy_.read();
    bool svalid = single_valid_.read();
    Code sres = single_result_.read();
    Node snode = single_node_.read();
    bool sinflight = serial_inflight_.read();
    unsigned slane = serial_lane_.read().to_uint();
    Coord ox = ox_.read(), oy = oy_.read(), ex = ex_.read(), ey = ey_.read();
    Coord cx = cx_.read(), cy = cy_.read();
    bool active = active_.read(), inflight = inflight_.read(), last = last_issued_.read();
    Node rnode = round_node_.read();
    unsigned rn = round_n_.read().to_uint(), rlane = round_lane_.read().to_uint();
    unsigned wr = wr_.read().to_uint(), rd = rd_.read().to_uint(), level = level_.read().to_uint();
    bool sdone = false, bdone = false;
    unsigned push_n = 0;
    for (unsigned j = 0; j < lanes_; ++j) lane_start[j].write(false), lane_node[j].write(0);

    // the single or descent conversion in flight
    const bool serial_now = serial_inflight_.read() && lane_done[serial_lane_.read().to_uint()].read();
    const Code serial_code = lane_result[serial_lane_.read().to_uint()].read();
    if (serial_now) sinflight = false;
    if (serial_now && single_busy_.read()) {
      sres = serial_code;
      svalid = true;
      sbusy = false;
      sdone = true;
    }
    // a new single or descent conversion (the register block admits one request at a time)
    Node serial_node = desc_conv_node.read();
    if (single_start.read()) {
      sbusy = true;
      snode = Node(wd.range(G::kNodeBits - 1, 0));
      serial_node = snode;
    }
    if (single_start.read() || desc_conv_start.read()) {
      slane = lane_of(serial_node);
      sinflight = true;
      lane_start[slane].write(true);
      lane_node[slane].write(serial_node);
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
      unsigned pop = 0;
      if (fifo_pop.read() && level_.read() != 0) pop = fifo_pop_pair.read() && level_.read() >= 2 ? 2 : 1;
      const bool round_done = inflight_.read() && lane_done[round_lane_.read().to_uint()].read();
      if (round_done) {  // every converter of the round finishes in this cycle
        push_n = rn;
        for (unsigned i = 0; i < rn; ++i) {
          const unsigned lane = (rlane + i) % lanes_;
          Word pdata = 0;
          pdata.range(regmap::fifo_data::kCodeLsb + B - 1, regmap::fifo_data::kCodeLsb) =
              lane_result[lane].read();
          pdata.range(regmap::fifo_data::kNodeLsb + G::kNodeBits - 1, regmap::fifo_data::kNodeLsb) =
              Node(round_node_.read().to_uint() + i);
          push_data_[i].write(pdata);
        }
        wr = wrap(wr + rn);
        inflight = false;
        if (last_issued_.read()) {
          active = false;
          bdone = true;
        }
      }
      bool any_busy = false;
      for (unsigned j = 0; j < lanes_; ++j) any_busy = any_busy || lane_busy[j].read();
      const unsigned x = cx_.read().to_uint(), row_left = ex_.read().to_uint() - x + 1;
      const unsigned n = row_left < lanes_ ? row_left : lanes_;
      const unsigned occupancy =
          level_.read().to_uint() + (inflight_.read() ? round_n_.read().to_uint() : 0u);
      const bool issue = active_.read() && !last_issued_.read() && (!inflight_.read() || round_done) &&
                         !any_busy && occupancy + n <= depth_;
      if (issue) {
        const unsigned first = x + W * cy_.read().to_uint();
        rlane = lane_of_x(x);
        for (unsigned i = 0; i < n; ++i) {
          const unsigned lane = (rlane + i) % lanes_;
          lane_start[lane].write(true);
          lane_node[lane].write(Node(first + i));
        }
        inflight = true;
        rnode = Node(first);
        rn = n;
        last = x + n - 1 == ex_.read().to_uint() && cy_.read() == ey_.read();
        if (x + n - 1 == ex_.read().to_uint()) {
          cx = ox_.read();
          cy = Coord(cy_.read() + 1);
        } else {
          cx = Coord(x + n);
        }
      }
      rd = wrap(rd + pop);
      level = level + push_n - pop;
    }

    serial_done.write(serial_now);
    serial_result.write(serial_code);
    single_done.write(sdone);
    burst_done.write(bdone);
    single_busy_next_.write(sbusy);
    single_valid_next_.write(svalid);
    single_result_next_.write(sres);
    single_node_next_.write(snode);
    serial_inflight_next_.write(sinflight);
    serial_lane_next_.write(Lane(slane));
    ox_next_.write(ox), oy_next_.write(oy), ex_next_.write(ex), ey_next_.write(ey);
    cx_next_.write(cx), cy_next_.write(cy);
    active_next_.write(active);
    inflight_next_.write(inflight);
    last_issued_next_.write(last);
    round_node_next_.write(rnode);
    round_n_next_.write(Lane(rn));
    round_lane_next_.write(Lane(rlane));
    wr_next_.write(Ptr(wr)), rd_next_.write(Ptr(rd)), level_next_.write(Level(level));
    push_n_.write(Lane(push_n));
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
    fifo_head2.write(mem_[wrap(rd_.read().to_uint() + 1)].read());
  }

  void regs() {
    single_busy_.write(false), single_valid_.write(false), single_result_.write(0), single_node_.write(0);
    serial_inflight_.write(false), serial_lane_.write(0);
    ox_.write(0), oy_.write(0), ex_.write(W - 1), ey_.write(H - 1), cx_.write(0), cy_.write(0);
    active_.write(false), inflight_.write(false), last_issued_.write(false);
    round_node_.write(0), round_n_.write(0), round_lane_.write(0);
    wr_.write(0), rd_.write(0), level_.write(0);
    for (auto& m : mem_) m.write(0);
    wait();
    while (true) {
      load(single_busy_, single_busy_next_);
      load(single_valid_, single_valid_next_);
      load(single_result_, single_result_next_);
      load(single_node_, single_node_next_);
      load(serial_inflight_, serial_inflight_next_);
      load(serial_lane_, serial_lane_next_);
      load(ox_, ox_next_), load(oy_, oy_next_);
      load(ex_, ex_next_), load(ey_, ey_next_);
      load(cx_, cx_next_), load(cy_, cy_next_);
      load(active_, active_next_);
      load(inflight_, inflight_next_);
      load(last_issued_, last_issued_next_);
      load(round_node_, round_node_next_);
      load(round_n_, round_n_next_);
      load(round_lane_, round_lane_next_);
      load(wr_, wr_next_), load(rd_, rd_next_), load(level_, level_next_);
      // FIFO memory write ports: a round's results in one cycle
      const unsigned base = wr_.read().to_uint(), n = push_n_.read().to_uint();
      for (unsigned i = 0; i < n; ++i) mem_[wrap(base + i)].write(push_data_[i].read());
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
