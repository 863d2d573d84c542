// APB (AMBA 3) bus-functional master for the rtl testbenches. It implements the host-facing
// hfgrid::rtl::BusInterface, so scenarios talk to the chip exactly as the host driver will.
// Call read()/write() only from an SC_THREAD. Transfers are back-to-back unless idle cycles are
// requested; each transfer records its wait states, and protocol properties of the slave
// (PSLVERR only in the completing cycle, a bounded number of wait states) are checked.
#pragma once

#include <cstdint>
#include <string>
#include <systemc>
#include <vector>

#include "hfgrid/rtl/bus_interface.h"

namespace hfgrid::tb {

using Word = sc_dt::sc_uint<32>;

class ApbMaster : public sc_core::sc_module, public rtl::BusInterface {
 public:
  sc_core::sc_in<bool> pclk{"pclk"};
  sc_core::sc_out<bool> psel{"psel"};
  sc_core::sc_out<bool> penable{"penable"};
  sc_core::sc_out<bool> pwrite{"pwrite"};
  sc_core::sc_out<Word> paddr{"paddr"};
  sc_core::sc_out<Word> pwdata{"pwdata"};
  sc_core::sc_in<Word> prdata{"prdata"};
  sc_core::sc_in<bool> pready{"pready"};
  sc_core::sc_in<bool> pslverr{"pslverr"};

  explicit ApbMaster(const sc_core::sc_module_name& name);

  rtl::BusRead read(std::uint32_t addr) override;
  rtl::BusStatus write(std::uint32_t addr, std::uint32_t data) override;

  /// Idle cycles (PSEL low) before each transfer; 0 = back-to-back.
  void set_idle_between(unsigned cycles) { idle_between_ = cycles; }
  /// Drives the bus idle for `cycles` clock cycles.
  void idle(unsigned cycles);
  /// An access phase with no setup phase before it (a protocol violation), completing when PREADY.
  rtl::BusRead access_without_setup(bool write, std::uint32_t addr, std::uint32_t data);

  unsigned last_wait_states() const { return last_wait_states_; }
  std::uint64_t transfers() const { return transfers_; }
  const std::vector<std::string>& violations() const { return violations_; }
  void set_max_wait_states(unsigned n) { max_wait_states_ = n; }

 private:
  unsigned idle_between_ = 0;
  unsigned last_wait_states_ = 0;
  unsigned max_wait_states_ = 10000;
  std::uint64_t transfers_ = 0;
  std::vector<std::string> violations_;
  sc_core::sc_time last_edge_ = sc_core::SC_ZERO_TIME;
  bool at_edge_ = false;

  void edge();
  void sync();
  rtl::BusRead transfer(bool write, std::uint32_t addr, std::uint32_t data, bool with_setup);
};

}  // namespace hfgrid::tb
