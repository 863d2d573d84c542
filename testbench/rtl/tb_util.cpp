#include "tb_util.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hfgrid::tb {

namespace rm = rtl::regmap;

std::string hex(std::uint32_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << v;
  return os.str();
}

std::uint32_t rd(TbContext& ctx, std::uint32_t addr) {
  const rtl::BusRead r = ctx.bus().read(addr);
  ctx.check(r.status == rtl::BusStatus::Ok, "read " + hex(addr) + " failed");
  return r.data;
}

void wr(TbContext& ctx, std::uint32_t addr, std::uint32_t data) {
  ctx.check(ctx.bus().write(addr, data) == rtl::BusStatus::Ok,
            "write " + hex(addr) + " <- " + hex(data) + " failed");
}

void expect_slverr(TbContext& ctx, bool write, std::uint32_t addr, std::uint32_t data,
                   std::uint32_t error_bit, const std::string& what) {
  const rtl::BusStatus s = write ? ctx.bus().write(addr, data) : ctx.bus().read(addr).status;
  ctx.check(s == rtl::BusStatus::SlaveError, what + ": expected PSLVERR");
  const std::uint32_t err = rd(ctx, rm::kError);
  ctx.check(err == error_bit, what + ": ERROR = " + hex(err) + ", expected " + hex(error_bit));
  ctx.check(rd(ctx, rm::kErrorAddr) == addr, what + ": ERROR_ADDR");
  ctx.check((rd(ctx, rm::kStatus) & rm::status::kError) != 0, what + ": STATUS.ERROR");
  ctx.check((rd(ctx, rm::kIrqStatus) & rm::irq::kError) != 0, what + ": IRQ_STATUS.ERROR");
  wr(ctx, rm::kError, err);
  wr(ctx, rm::kIrqStatus, rm::irq::kError);
  ctx.check(rd(ctx, rm::kError) == 0, what + ": ERROR cleared");
}

std::uint32_t pack_cells(const Cells& cells, unsigned first) {
  std::uint32_t word = 0;
  for (unsigned i = 0; i < rm::kCellsPerWord; ++i) word |= std::uint32_t{cells[first + i]} << (4 * i);
  return word;
}

void write_cells(TbContext& ctx, const Cells& cells, bool apply) {
  wr(ctx, rm::kCellAddr, 0);
  for (unsigned i = 0; i < cells.size(); i += rm::kCellsPerWord) wr(ctx, rm::kCellData, pack_cells(cells, i));
  if (apply) wr(ctx, rm::kCtrl, rm::ctrl::kApply);
}

Cells read_cells(TbContext& ctx) {
  Cells cells(ctx.cells());
  wr(ctx, rm::kCellAddr, 0);
  for (unsigned i = 0; i < cells.size(); i += rm::kCellsPerWord) {
    const std::uint32_t word = rd(ctx, rm::kCellData);
    for (unsigned j = 0; j < rm::kCellsPerWord; ++j)
      cells[i + j] = static_cast<std::uint8_t>((word >> (4 * j)) & 0xF);
  }
  return cells;
}

Cells random_cells(TbContext& ctx, double free_fraction) {
  Cells cells(ctx.cells());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> kind(1, kCellKindCount - 1);
  for (auto& c : cells) c = u(ctx.rng) < free_fraction ? 0 : static_cast<std::uint8_t>(kind(ctx.rng));
  return cells;
}

Controls reference_controls(unsigned w, unsigned h, const Cells& cells) {
  Controls c;
  auto kind = [&](unsigned x, unsigned y) { return static_cast<CellKind>(cells[x + w * y]); };
  auto neumann = [&](int x, int y) {  // the ring (outside the array) is never Neumann
    return x >= 0 && y >= 0 && x < static_cast<int>(w) && y < static_cast<int>(h) &&
           kind(static_cast<unsigned>(x), static_cast<unsigned>(y)) == CellKind::NeumannObstacle;
  };
  for (unsigned y = 0; y < h; ++y)
    for (unsigned x = 0; x < w; ++x) {
      const CellKind k = kind(x, y);
      c.clamp_hi.push_back(k == CellKind::DirichletObstacle || k == CellKind::Source);
      c.clamp_lo.push_back(k == CellKind::Goal);
    }
  for (int y = 0; y < static_cast<int>(h); ++y)
    for (int x = 0; x <= static_cast<int>(w); ++x) c.h_edge.push_back(!neumann(x - 1, y) && !neumann(x, y));
  for (int y = 0; y <= static_cast<int>(h); ++y)
    for (int x = 0; x < static_cast<int>(w); ++x) c.v_edge.push_back(!neumann(x, y - 1) && !neumann(x, y));
  return c;
}

Controls chip_controls(TbContext& ctx) {
  return {ctx.clamp_hi(), ctx.clamp_lo(), ctx.h_edge_en(), ctx.v_edge_en()};
}

void check_controls(TbContext& ctx, const Cells& cells, const std::string& what) {
  const Controls want = reference_controls(ctx.width(), ctx.height(), cells);
  const Controls got = chip_controls(ctx);
  ctx.check(got.clamp_hi == want.clamp_hi, what + ": clamp_hi");
  ctx.check(got.clamp_lo == want.clamp_lo, what + ": clamp_lo");
  ctx.check(got.h_edge == want.h_edge, what + ": h_edge_en");
  ctx.check(got.v_edge == want.v_edge, what + ": v_edge_en");
}

Snapshot snapshot(TbContext& ctx) {
  Snapshot s;
  const std::uint32_t ptr = rd(ctx, rm::kCellAddr);
  for (std::uint32_t a : {rm::kGateDac, rm::kClampDac, rm::kSettleCycles, rm::kCellAddr, rm::kIrqEnable,
                          rm::kBurstOrigin, rm::kBurstEnd, rm::kAdcNode, rm::kDescNode})
    s.regs.push_back(rd(ctx, a));
  s.regs.push_back(rd(ctx, rm::kStatus) &
                   (rm::status::kSettled | rm::status::kGoalPresent | rm::status::kPending));
  s.cells = read_cells(ctx);
  wr(ctx, rm::kCellAddr, ptr);
  s.controls = chip_controls(ctx);
  s.gate = ctx.gate_dac();
  s.clamp = ctx.clamp_dac();
  return s;
}

unsigned ideal_code(double volt, double v_high_volt, unsigned bits) {
  const double full = static_cast<double>(1u << bits);
  const double x = std::floor(volt / v_high_volt * full);
  if (!(x > 0)) return 0;
  return x >= full - 1 ? (1u << bits) - 1 : static_cast<unsigned>(x);
}

DescentRef reference_descent(unsigned w, unsigned h, const Cells& cells, const std::vector<unsigned>& codes,
                             unsigned centre) {
  DescentRef r;
  const int cx = static_cast<int>(centre % w), cy = static_cast<int>(centre / w);
  r.centre_code = codes[centre];
  r.at_goal = static_cast<CellKind>(cells[centre]) == CellKind::Goal;
  // The 2n = 4 neighbours, numbered in ascending linear index: (x, y-1), (x-1, y), (x+1, y), (x, y+1).
  const int dx[4] = {0, -1, 1, 0}, dy[4] = {-1, 0, 0, 1};
  struct Cand {
    unsigned node, dir, code;
  };
  std::vector<Cand> cands;
  for (unsigned d = 0; d < 4; ++d) {
    const int x = cx + dx[d], y = cy + dy[d];
    if (x < 0 || y < 0 || x >= static_cast<int>(w) || y >= static_cast<int>(h)) continue;
    const unsigned n = static_cast<unsigned>(x) + w * static_cast<unsigned>(y);
    if (is_blocked(static_cast<CellKind>(cells[n]))) continue;
    cands.push_back({n, d, codes[n]});
  }
  if (cands.empty()) {
    r.none = true;
    r.next = centre;
    return r;
  }
  // Lowest code; among equal codes the lowest node index (stable_sort keeps ascending order).
  std::stable_sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.code < b.code; });
  r.next = cands.front().node;
  r.dir = cands.front().dir;
  r.best_code = cands.front().code;
  r.lower = r.best_code < r.centre_code;
  return r;
}

void wait_idle(TbContext& ctx, unsigned max_polls) {
  for (unsigned i = 0; i < max_polls; ++i)
    if ((rd(ctx, rm::kStatus) & rm::status::kBusy) == 0) return;
  ctx.check(false, "chip stayed busy");
}

}  // namespace hfgrid::tb
