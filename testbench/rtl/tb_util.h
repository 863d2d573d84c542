// Helpers shared by the chip-level scenarios: register access with checks, cell programming,
// a snapshot of the chip's configuration, and the testbench's own software references (cell
// decode, ideal ADC, steepest-descent neighbour) written independently of rtl/.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/cell_kind.h"
#include "hfgrid/rtl/register_map.h"
#include "tb_context.h"

namespace hfgrid::tb {

std::string hex(std::uint32_t v);

/// Reads `addr` and checks that it succeeded.
std::uint32_t rd(TbContext& ctx, std::uint32_t addr);
/// Writes `addr` and checks that it succeeded.
void wr(TbContext& ctx, std::uint32_t addr, std::uint32_t data);
/// Runs a transfer that must fail with PSLVERR and raise exactly `error_bit`; checks ERROR and
/// ERROR_ADDR, then clears ERROR and IRQ_STATUS.ERROR.
void expect_slverr(TbContext& ctx, bool write, std::uint32_t addr, std::uint32_t data,
                   std::uint32_t error_bit, const std::string& what);

/// Codes of every cell, linear index x + W * y.
using Cells = std::vector<std::uint8_t>;
/// Writes every cell from CELL_ADDR 0 into the shadow memory, then (with `apply`) CTRL.APPLY.
void write_cells(TbContext& ctx, const Cells& cells, bool apply = true);
Cells read_cells(TbContext& ctx);
Cells random_cells(TbContext& ctx, double free_fraction);
std::uint32_t pack_cells(const Cells& cells, unsigned first);

/// The analog controls a cell configuration must produce (testbench reference).
struct Controls {
  std::vector<bool> clamp_hi, clamp_lo, h_edge, v_edge;
  bool operator==(const Controls&) const = default;
};
Controls reference_controls(unsigned w, unsigned h, const Cells& cells);
Controls chip_controls(TbContext& ctx);
/// Checks the analog interface against the reference for `cells`.
void check_controls(TbContext& ctx, const Cells& cells, const std::string& what);

/// Everything a rejected transfer must leave unchanged.
struct Snapshot {
  std::vector<std::uint32_t> regs;
  Cells cells;
  Controls controls;
  unsigned gate = 0, clamp = 0;
  bool operator==(const Snapshot&) const = default;
};
Snapshot snapshot(TbContext& ctx);

/// Ideal B-bit code of `volt` for full scale `v_high_volt`: floor(v / V_high * 2^B), clipped.
unsigned ideal_code(double volt, double v_high_volt, unsigned bits);

/// Software reference of the descent step unit.
struct DescentRef {
  unsigned next = 0, dir = 0, centre_code = 0, best_code = 0;
  bool lower = false, none = false, at_goal = false;
};
DescentRef reference_descent(unsigned w, unsigned h, const Cells& cells, const std::vector<unsigned>& codes,
                             unsigned centre);

/// Waits (polling STATUS) until BUSY is low.
void wait_idle(TbContext& ctx, unsigned max_polls = 100000);

}  // namespace hfgrid::tb
