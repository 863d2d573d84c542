// Chip-level testbench driver:
//   tb_chip --chip WxH-adcB --test NAME [--adcs K] [--vcd FILE] [--seed N]
// Runs one scenario (tb_scenarios_*.cpp) on one chip configuration; exit 0 when every check
// passed, 1 when one failed, 2 on bad arguments.
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <systemc>

#include "tb_top.h"

namespace {

using hfgrid::tb::Scenario;

// SystemC appends ".vcd" to the trace file's name.
std::string base_name(const std::string& vcd) {
  return vcd.size() > 4 && vcd.substr(vcd.size() - 4) == ".vcd" ? vcd.substr(0, vcd.size() - 4) : vcd;
}

template <unsigned W, unsigned H, unsigned B>
int run(Scenario scenario, unsigned lanes, const std::string& vcd, unsigned long seed) {
  if (!hfgrid::rtl::regmap::adc_lanes_valid(W, lanes)) {
    std::cerr << "tb_chip: --adcs " << lanes << ": expected 1..256 dividing the width " << W << "\n";
    return 2;
  }
  hfgrid::tb::TbTop<W, H, B> top("tb", scenario, lanes);
  top.rng.seed(seed);
  sc_core::sc_trace_file* tf = nullptr;
  if (!vcd.empty()) {
    tf = sc_core::sc_create_vcd_trace_file(base_name(vcd).c_str());
    top.trace(tf);
  }
  sc_core::sc_start(sc_core::sc_time(200, sc_core::SC_MS));  // a hang guard: 2e7 cycles
  if (tf != nullptr) {
    sc_core::sc_close_vcd_trace_file(tf);
    std::ifstream written(base_name(vcd) + ".vcd");
    std::string first;
    std::getline(written, first);
    top.check(written.good() && !first.empty(), "VCD file " + base_name(vcd) + ".vcd written");
  }
  if (!top.finished()) top.check(false, "scenario did not finish (timeout)");
  std::cout << top.check.checks() << " checks, " << top.check.failures() << " failed, " << top.cycle()
            << " cycles\n";
  return top.check.failures() == 0 ? 0 : 1;
}

int usage(const char* msg) {
  std::cerr << "tb_chip: " << msg
            << "\nusage: tb_chip --chip {16x16,64x64}-adc{8,10,12}|100x100-adc10|256x256-adc12 --test NAME\n"
               "               [--adcs K] [--vcd FILE] [--seed N]\n"
               "scenarios:";
  for (const auto& s : hfgrid::tb::scenarios()) std::cerr << "\n  " << s.name << "  " << s.what;
  std::cerr << "\n";
  return 2;
}

}  // namespace

int sc_main(int argc, char* argv[]) {
  std::string chip, test, vcd;
  unsigned long seed = 12345;
  unsigned long lanes = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage(("missing value after " + a).c_str());
    if (a == "--chip")
      chip = argv[++i];
    else if (a == "--test")
      test = argv[++i];
    else if (a == "--vcd")
      vcd = argv[++i];
    else if (a == "--seed")
      seed = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--adcs") {
      char* end = nullptr;
      lanes = std::strtoul(argv[++i], &end, 10);
      if (end == argv[i] || *end != '\0' || lanes > 65535) return usage("--adcs: expected a number");
    } else
      return usage(("unknown option " + a).c_str());
  }
  Scenario scenario = nullptr;
  for (const auto& s : hfgrid::tb::scenarios())
    if (test == s.name) scenario = s.run;
  if (scenario == nullptr) return usage(("unknown --test '" + test + "'").c_str());
  sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated", sc_core::SC_DO_NOTHING);
  if (chip == "16x16-adc8") return run<16, 16, 8>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "16x16-adc10") return run<16, 16, 10>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "16x16-adc12") return run<16, 16, 12>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "64x64-adc8") return run<64, 64, 8>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "64x64-adc10") return run<64, 64, 10>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "64x64-adc12") return run<64, 64, 12>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "100x100-adc10") return run<100, 100, 10>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  if (chip == "256x256-adc12") return run<256, 256, 12>(scenario, static_cast<unsigned>(lanes), vcd, seed);
  return usage(("unknown --chip '" + chip + "'").c_str());
}
