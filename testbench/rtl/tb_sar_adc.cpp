// Block testbench of the SAR ADC logic, for every resolution 6..14 at once: each SarAdc<B>
// converts against its own ideal comparator (V_held >= V_high * code / 2^B, V_high = 1 V).
// Checks, per B: the ramp (middle of every code), every code boundary (on it -> k, one ulp
// below -> k - 1), clipping, the binary-search sequence of trial codes, the sample phase and
// the conversion time (done exactly kSampleCycles + B edges after start).
// Usage: tb_sar_adc [--vcd FILE]; exit 1 when a check failed.
#include <cmath>
#include <iostream>
#include <string>
#include <systemc>
#include <vector>

#include "hfgrid/rtl/sar_adc.h"

namespace {

constexpr unsigned kNodeBits = 4;
unsigned g_failures = 0, g_checks = 0, g_running = 0;

void check(bool ok, const std::string& what) {
  ++g_checks;
  if (!ok && ++g_failures <= 40) std::cerr << "FAIL " << what << "\n";
}

template <unsigned B>
class AdcBench : public sc_core::sc_module {
 public:
  using Adc = hfgrid::rtl::SarAdc<B, kNodeBits>;
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_in<bool> rst_n{"rst_n"};

  SC_HAS_PROCESS(AdcBench);
  explicit AdcBench(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    adc_.clk(clk), adc_.rst_n(rst_n), adc_.start(start_), adc_.node(node_), adc_.comp(comp_);
    adc_.mux_addr(mux_), adc_.sample(sample_), adc_.dac_code(dac_), adc_.result(result_);
    adc_.done(done_), adc_.busy(busy_);
    SC_METHOD(comparator);
    sensitive << dac_ << held_changed_;
    SC_THREAD(stimulus);
    ++g_running;
  }
  void trace(sc_core::sc_trace_file* tf) const { adc_.trace(tf); }

 private:
  Adc adc_{"adc"};
  sc_core::sc_signal<bool> start_{"start"}, comp_{"comp"}, sample_{"sample"}, done_{"done"}, busy_{"busy"};
  sc_core::sc_signal<sc_dt::sc_uint<kNodeBits>> node_{"node"}, mux_{"mux"};
  sc_core::sc_signal<sc_dt::sc_uint<B>> dac_{"dac"}, result_{"result"};
  sc_core::sc_event held_changed_;
  double input_volt_ = 0, held_volt_ = 0;
  static constexpr double kVHighVolt = 1.0;

  void comparator() {
    comp_.write(held_volt_ >= kVHighVolt * dac_.read().to_uint() / static_cast<double>(1u << B));
  }

  unsigned convert(double volt, unsigned node) {
    input_volt_ = volt;
    start_.write(true);
    node_.write(node);
    wait(clk.posedge_event());  // the edge that sees start
    start_.write(false);
    std::vector<unsigned> trials;
    unsigned edges = 0, sample_edges = 0;
    while (edges <= Adc::kConversionCycles + 1) {
      wait(clk.posedge_event());
      ++edges;
      if (!busy_.read()) break;  // busy was low in the cycle before this edge
      if (sample_.read()) {      // track while sample is high (the S/H is analog, modelled here)
        ++sample_edges;
        check(mux_.read().to_uint() == node, "mux address during the sample phase");
        held_volt_ = input_volt_;
        held_changed_.notify(sc_core::SC_ZERO_TIME);
      } else {
        trials.push_back(dac_.read().to_uint());
      }
    }
    // The edge that saw start plus edges - 1 edges with busy high: busy for edges - 1 cycles.
    check(edges - 1 == Adc::kConversionCycles,
          "B = " + std::to_string(B) + ": busy for S + B cycles, was " + std::to_string(edges - 1));
    check(sample_edges == hfgrid::rtl::regmap::kSampleCycles, "sample phase length");
    check(done_.read(), "done with the result");
    const unsigned code = result_.read().to_uint();
    // Binary search reference: trial i = decided bits | 1 << i, bit kept when V >= V_dac(trial).
    unsigned decided = 0;
    bool seq_ok = trials.size() == B;
    for (unsigned i = 0; i < B && seq_ok; ++i) {
      const unsigned bit = B - 1 - i, trial = decided | (1u << bit);
      seq_ok = trials[i] == trial;
      if (volt >= kVHighVolt * trial / static_cast<double>(1u << B)) decided = trial;
    }
    check(seq_ok, "B = " + std::to_string(B) + ": trial codes follow the binary search");
    check(code == decided, "result equals the search's last decision");
    wait(clk.posedge_event());
    check(!done_.read(), "done is a one-cycle pulse");
    return code;
  }

  void stimulus() {
    wait(rst_n.posedge_event());
    wait(clk.posedge_event());
    const unsigned full = 1u << B;
    const double lsb = kVHighVolt / full;
    unsigned wrong = 0;
    const unsigned stride = B <= 10 ? 1 : (1u << (B - 10));  // every code up to 10 bits, 1024 codes above
    for (unsigned k = 0; k < full; k += stride)
      if (convert((k + 0.5) * lsb, k % 16) != k) ++wrong;
    check(wrong == 0, "B = " + std::to_string(B) + ": ramp, " + std::to_string(wrong) + " wrong");
    wrong = 0;
    for (unsigned k = stride; k < full; k += stride) {
      const double v = kVHighVolt * k / static_cast<double>(full);
      if (convert(v, 1) != k) ++wrong;
      if (convert(std::nextafter(v, -1.0), 2) != k - 1) ++wrong;
    }
    if (stride > 1) {  // the top codes explicitly
      for (unsigned k = full - 3; k < full; ++k) {
        const double v = kVHighVolt * k / static_cast<double>(full);
        if (convert(v, 1) != k || convert(std::nextafter(v, -1.0), 2) != k - 1) ++wrong;
      }
    }
    check(wrong == 0, "B = " + std::to_string(B) + ": code boundaries, " + std::to_string(wrong) + " wrong");
    check(convert(0.0, 3) == 0, "0 V -> 0");
    check(convert(-0.5, 3) == 0, "negative -> 0");
    check(convert(kVHighVolt, 3) == full - 1, "V_high -> full code");
    check(convert(2 * kVHighVolt, 3) == full - 1, "2 V_high -> full code");
    if (--g_running == 0) sc_core::sc_stop();
  }
};

class Top : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(Top);
  explicit Top(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {
    b6.clk(clk), b7.clk(clk), b8.clk(clk), b9.clk(clk), b10.clk(clk), b11.clk(clk), b12.clk(clk),
        b13.clk(clk), b14.clk(clk);
    b6.rst_n(rst_n), b7.rst_n(rst_n), b8.rst_n(rst_n), b9.rst_n(rst_n), b10.rst_n(rst_n), b11.rst_n(rst_n);
    b12.rst_n(rst_n), b13.rst_n(rst_n), b14.rst_n(rst_n);
    SC_THREAD(reset);
  }
  void trace(sc_core::sc_trace_file* tf) const {
    b6.trace(tf), b7.trace(tf), b8.trace(tf), b9.trace(tf), b10.trace(tf), b11.trace(tf), b12.trace(tf);
    b13.trace(tf), b14.trace(tf);
  }
  sc_core::sc_clock clk{"clk", 10, sc_core::SC_NS};
  sc_core::sc_signal<bool> rst_n{"rst_n"};
  AdcBench<6> b6{"b6"};
  AdcBench<7> b7{"b7"};
  AdcBench<8> b8{"b8"};
  AdcBench<9> b9{"b9"};
  AdcBench<10> b10{"b10"};
  AdcBench<11> b11{"b11"};
  AdcBench<12> b12{"b12"};
  AdcBench<13> b13{"b13"};
  AdcBench<14> b14{"b14"};

 private:
  void reset() {
    rst_n.write(false);
    wait(25, sc_core::SC_NS);
    rst_n.write(true);
  }
};

}  // namespace

int sc_main(int argc, char* argv[]) {
  std::string vcd;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--vcd" && i + 1 < argc) {
      vcd = argv[++i];
    } else {
      std::cerr << "usage: tb_sar_adc [--vcd FILE]\n";
      return 2;
    }
  }
  Top top("top");
  sc_core::sc_trace_file* tf = nullptr;
  if (!vcd.empty()) {
    if (vcd.size() > 4 && vcd.substr(vcd.size() - 4) == ".vcd") vcd.resize(vcd.size() - 4);
    tf = sc_core::sc_create_vcd_trace_file(vcd.c_str());
    top.trace(tf);
  }
  sc_core::sc_start(sc_core::sc_time(100, sc_core::SC_MS));
  if (tf != nullptr) sc_core::sc_close_vcd_trace_file(tf);
  if (g_running != 0) check(false, "timeout: a bench did not finish");
  std::cout << g_checks << " checks, " << g_failures << " failed\n";
  return g_failures == 0 ? 0 : 1;
}
