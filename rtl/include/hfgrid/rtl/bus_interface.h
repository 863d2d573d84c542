// The host-facing bus interface of the chip: 32-bit register reads and writes, and the chip's
// interrupt line.
//
// The host driver reaches the chip only through this interface. Implementations: the emulated
// chip's bus transport (runs APB transfers in the SystemC simulation), the testbench's APB
// bus-functional master, and silicon behind a real bus bridge. No SystemC in this header.
#pragma once

#include <cstdint>

namespace hfgrid::rtl {

/// Outcome of one transfer. SlaveError is APB's PSLVERR: the chip rejected the transfer, set a
/// flag in its ERROR register and changed nothing else (see docs/chip.md, "PSLVERR").
enum class BusStatus : std::uint8_t { Ok = 0, SlaveError = 1 };

constexpr const char* to_string(BusStatus s) { return s == BusStatus::Ok ? "ok" : "slave-error"; }

/// Result of a read: the data is meaningful only when status is Ok.
struct BusRead {
  BusStatus status = BusStatus::Ok;
  std::uint32_t data = 0;
  explicit operator bool() const { return status == BusStatus::Ok; }
};

/// 32-bit register access, byte addresses (word-aligned; see hfgrid/rtl/register_map.h).
class BusInterface {
 public:
  virtual ~BusInterface() = default;
  virtual BusRead read(std::uint32_t addr) = 0;
  virtual BusStatus write(std::uint32_t addr, std::uint32_t data) = 0;
};

/// The chip's interrupt line, as a transport offers it (the emulated chip does; a bus bridge to
/// silicon would wire it to a host interrupt). Without one the host driver polls STATUS.
class ChipIrq {
 public:
  virtual ~ChipIrq() = default;
  /// Waits until irq is high or `max_cycles` clock cycles have passed; true when irq is high.
  virtual bool wait(std::uint64_t max_cycles) = 0;
};

}  // namespace hfgrid::rtl
