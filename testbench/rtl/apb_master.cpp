#include "apb_master.h"

#include <sstream>

namespace hfgrid::tb {

ApbMaster::ApbMaster(const sc_core::sc_module_name& name) : sc_core::sc_module(name) {}

void ApbMaster::edge() {
  sc_core::wait(pclk.posedge_event());
  last_edge_ = sc_core::sc_time_stamp();
  at_edge_ = true;
}

// Positions the master just after a rising edge (where it drives the next phase).
void ApbMaster::sync() {
  if (!(at_edge_ && sc_core::sc_time_stamp() == last_edge_)) edge();
}

void ApbMaster::idle(unsigned cycles) {
  sync();
  psel.write(false);
  penable.write(false);
  for (unsigned i = 0; i < cycles; ++i) edge();
}

rtl::BusRead ApbMaster::transfer(bool write, std::uint32_t addr, std::uint32_t data, bool with_setup) {
  sync();
  for (unsigned i = 0; i < idle_between_; ++i) {
    psel.write(false);
    penable.write(false);
    edge();
  }
  psel.write(true);
  pwrite.write(write);
  paddr.write(addr);
  pwdata.write(write ? data : 0xDEADBEEFu);  // PWDATA is undefined in a read
  if (with_setup) {
    penable.write(false);  // setup phase
    edge();
  }
  penable.write(true);  // access phase
  edge();
  unsigned waits = 0;
  while (!pready.read()) {
    if (pslverr.read()) {
      std::ostringstream os;
      os << "PSLVERR high in a wait state at " << sc_core::sc_time_stamp() << " (addr 0x" << std::hex << addr
         << ")";
      violations_.push_back(os.str());
    }
    if (++waits > max_wait_states_) {
      std::ostringstream os;
      os << "more than " << max_wait_states_ << " wait states (addr 0x" << std::hex << addr << ")";
      violations_.push_back(os.str());
      break;
    }
    edge();
  }
  rtl::BusRead r;
  r.status = pslverr.read() ? rtl::BusStatus::SlaveError : rtl::BusStatus::Ok;
  r.data = static_cast<std::uint32_t>(prdata.read().to_uint());
  last_wait_states_ = waits;
  ++transfers_;
  psel.write(false);
  penable.write(false);
  return r;
}

rtl::BusRead ApbMaster::read(std::uint32_t addr) { return transfer(false, addr, 0, true); }

rtl::BusStatus ApbMaster::write(std::uint32_t addr, std::uint32_t data) {
  return transfer(true, addr, data, true).status;
}

rtl::BusRead ApbMaster::access_without_setup(bool write, std::uint32_t addr, std::uint32_t data) {
  idle(1);
  return transfer(write, addr, data, false);
}

}  // namespace hfgrid::tb
