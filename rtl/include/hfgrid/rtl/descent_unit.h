// Descent step unit: the chip's own path follower. Given a centre node it converts the centre
// and its 2n = 4 neighbours and returns the neighbour of lowest potential, i.e. the direction of
// steepest descent of the harmonic function on the grid (Connolly & Grupen 1993 §3: paths follow
// the negative gradient; analog planners read paths out by comparing neighbours, Tarassenko &
// Blake 1990). Neighbours are visited in ascending linear index (-y, -x, +x, +y); a neighbour
// replaces the best so far only when its code is strictly lower, so ties go to the lowest index.
// Neighbours outside the array (the ring, at V_high) and blocked cells (is_blocked in
// hfgrid/core/cell_kind.h: obstacles and sources) are skipped without a conversion.
#pragma once

#include "hfgrid/rtl/sc_common.h"

namespace hfgrid::rtl {

template <unsigned W, unsigned H, unsigned B>
class DescentUnit : public sc_module {
 public:
  using G = Geometry<W, H>;
  using Node = sc_uint<G::kNodeBits>;
  using Code = sc_uint<B>;
  using CellCode = sc_uint<kCellCodeBits>;

  sc_in<bool> clk{"clk"};
  sc_in<bool> rst_n{"rst_n"};
  sc_in<Word> wdata{"wdata"};
  sc_in<bool> start{"start"};  ///< DESC_NODE write: centre node in wdata
  sc_in<CellCode> probe_code{"probe_code"};
  sc_in<bool> adc_done{"adc_done"};
  sc_in<Code> adc_result{"adc_result"};
  sc_out<Node> probe_addr{"probe_addr"};
  sc_out<bool> conv_start{"conv_start"};
  sc_out<Node> conv_node{"conv_node"};
  sc_out<bool> busy{"busy"};
  sc_out<bool> done{"done"};
  sc_out<Node> centre{"centre"};  ///< DESC_NODE read-back
  sc_out<Word> result{"result"};  ///< DESC_RESULT
  sc_out<Word> codes{"codes"};    ///< DESC_CODES

  SC_HAS_PROCESS(DescentUnit);
  explicit DescentUnit(const sc_module_name& name) : sc_module(name) {
    SC_METHOD(comb);
    sensitive << wdata << start << probe_code << adc_done << adc_result << state_ << k_ << centre_ << best_
              << best_dir_ << best_code_ << have_best_ << centre_code_ << at_goal_ << result_ << codes_;
    SC_METHOD(outputs);
    sensitive << state_ << done_ << centre_ << result_ << codes_;
    SC_CTHREAD(regs, clk.pos());
    async_reset_signal_is(rst_n, false);
  }

  void trace(sc_trace_file* tf) const {
    trace_sig(tf, start), trace_sig(tf, probe_addr), trace_sig(tf, probe_code), trace_sig(tf, conv_start);
    trace_sig(tf, conv_node), trace_sig(tf, busy), trace_sig(tf, done), trace_sig(tf, result);
    trace_sig(tf, codes), trace_sig(tf, state_), trace_sig(tf, k_), trace_sig(tf, best_);
  }

 private:
  enum : unsigned { kIdle = 0, kProbe = 1, kWait = 2 };

  sc_signal<sc_uint<2>> state_{"state"}, state_next_{"state_next"};
  sc_signal<sc_uint<3>> k_{"k"}, k_next_{"k_next"};  // 0 centre, 1..4 neighbours
  sc_signal<Node> centre_{"centre_q"}, centre_next_{"centre_next"};
  sc_signal<Node> best_{"best"}, best_next_{"best_next"};
  sc_signal<sc_uint<2>> best_dir_{"best_dir"}, best_dir_next_{"best_dir_next"};
  sc_signal<Code> best_code_{"best_code"}, best_code_next_{"best_code_next"};
  sc_signal<bool> have_best_{"have_best"}, have_best_next_{"have_best_next"};
  sc_signal<Code> centre_code_{"centre_code"}, centre_code_next_{"centre_code_next"};
  sc_signal<bool> at_goal_{"at_goal"}, at_goal_next_{"at_goal_next"};
  sc_signal<Word> result_{"result_q"}, result_next_{"result_next"};
  sc_signal<Word> codes_{"codes_q"}, codes_next_{"codes_next"};
  sc_signal<bool> done_{"done_q"}, done_next_{"done_next"};

  /// Candidate k of `c`: the centre (k = 0) or neighbour k - 1; false when outside the array.
  static bool candidate(unsigned c, unsigned k, unsigned& node) {
    const unsigned x = c % W, y = c / W;
    bool inside = true;
    switch (k) {
      case 0: break;
      case 1 + regmap::desc::kNorth: inside = y > 0; break;
      case 1 + regmap::desc::kWest: inside = x > 0; break;
      case 1 + regmap::desc::kEast: inside = x + 1 < W; break;
      default: inside = y + 1 < H; break;  // kSouth
    }
    node = c;
    if (inside && k == 1 + regmap::desc::kNorth) node = c - W;
    if (inside && k == 1 + regmap::desc::kWest) node = c - 1;
    if (inside && k == 1 + regmap::desc::kEast) node = c + 1;
    if (inside && k == 1 + regmap::desc::kSouth) node = c + W;
    return inside;
  }

  void comb() {
    sc_uint<2> state = state_.read();
    sc_uint<3> k = k_.read();
    Node ctr = centre_.read(), best = best_.read();
    sc_uint<2> bdir = best_dir_.read();
    Code bcode = best_code_.read(), ccode = centre_code_.read();
    bool have = have_best_.read(), goal = at_goal_.read();
    Word res = result_.read(), cds = codes_.read();
    bool fin = false, conv = false;
    unsigned cand = ctr.to_uint();
    const bool cand_ok = candidate(ctr.to_uint(), k.to_uint(), cand);
    bool next_k = false;

    switch (state.to_uint()) {
      case kIdle:
        if (start.read()) {
          ctr = Node(wdata.read().range(G::kNodeBits - 1, 0));
          state = kProbe;
          k = 0;
          have = false;
          best = ctr;
          bdir = 0;
          bcode = 0;
        }
        break;
      case kProbe:
        if (k == 0) goal = code_in(kGoalCodes, probe_code.read().to_uint());
        if (k == 0 || (cand_ok && !code_in(kBlockedCodes, probe_code.read().to_uint()))) {
          conv = true;
          state = kWait;
        } else {
          next_k = true;
        }
        break;
      default:  // kWait
        if (adc_done.read()) {
          const Code r = adc_result.read();
          if (k == 0) {
            ccode = r;
          } else if (!have || r < best_code_.read()) {  // strict: ties keep the lower index
            have = true;
            best = Node(cand);
            bdir = sc_uint<2>(k.to_uint() - 1);
            bcode = r;
          }
          next_k = true;
        }
        break;
    }
    if (next_k) {
      if (k == 4) {
        fin = true;
        state = kIdle;
        res = 0;
        res.range(regmap::desc::kNextLsb + G::kNodeBits - 1, regmap::desc::kNextLsb) = have ? best : ctr;
        res.range(regmap::desc::kDirLsb + regmap::desc::kDirBits - 1, regmap::desc::kDirLsb) =
            have ? bdir : sc_uint<2>(0);
        res[regmap::desc::kLowerBit] = have && bcode < ccode;
        res[regmap::desc::kNoneBit] = !have;
        res[regmap::desc::kAtGoalBit] = goal;
        res[regmap::desc::kValidBit] = true;
        cds = 0;
        cds.range(regmap::desc::kCentreCodeLsb + B - 1, regmap::desc::kCentreCodeLsb) = ccode;
        cds.range(regmap::desc::kBestCodeLsb + B - 1, regmap::desc::kBestCodeLsb) = have ? bcode : Code(0);
      } else {
        k = k + 1;
        state = kProbe;
      }
    }
    probe_addr.write(Node(cand));
    conv_start.write(conv);
    conv_node.write(Node(cand));
    state_next_.write(state), k_next_.write(k), centre_next_.write(ctr), best_next_.write(best);
    best_dir_next_.write(bdir), best_code_next_.write(bcode), have_best_next_.write(have);
    centre_code_next_.write(ccode), at_goal_next_.write(goal), result_next_.write(res);
    codes_next_.write(cds), done_next_.write(fin);
  }

  void outputs() {
    busy.write(state_.read() != kIdle);
    done.write(done_.read());
    centre.write(centre_.read());
    result.write(result_.read());
    codes.write(codes_.read());
  }

  void regs() {
    state_.write(kIdle), k_.write(0), centre_.write(0), best_.write(0), best_dir_.write(0);
    best_code_.write(0), have_best_.write(false), centre_code_.write(0), at_goal_.write(false);
    result_.write(0), codes_.write(0), done_.write(false);
    wait();
    while (true) {
      load(state_, state_next_), load(k_, k_next_), load(centre_, centre_next_);
      load(best_, best_next_), load(best_dir_, best_dir_next_);
      load(best_code_, best_code_next_), load(have_best_, have_best_next_);
      load(centre_code_, centre_code_next_), load(at_goal_, at_goal_next_);
      load(result_, result_next_), load(codes_, codes_next_), load(done_, done_next_);
      wait();
    }
  }
};

}  // namespace hfgrid::rtl
