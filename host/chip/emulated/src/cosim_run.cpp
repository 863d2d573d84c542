// `hfgrid cosim` as a library call (cosim_run.h).
#include "hfgrid/chip/cosim_run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/cosim/emulated_chip.h"

namespace hfgrid {

namespace {

// The digital reference of one settle: the same array image (map, goals, padding) solved by
// CHOLMOD with ideal clamps, phi per array cell.
std::vector<double> reference_phi(const std::vector<CellKind>& cells, unsigned w, unsigned h) {
  Grid g(GridShape({Index{w}, Index{h}}));
  g.cells() = cells;
  return compute_field(g, BoundaryMix::Given, 1.0, Method::Cholmod).field.phi_values();
}

}  // namespace

CosimReport run_cosim(ChipSession& s, const CosimRequest& req) {
  const Grid& map = req.map;
  if (map.dims() != 2) throw InputError("--map: the chip's maps are 2-D");
  if (!(req.k >= 0.0 && req.k <= 1.0))
    throw InputError("--k: must lie in [0, 1], got " + std::to_string(req.k));
  if (req.mix == BoundaryMix::Given) throw InputError("--bc: dirichlet, neumann or mixed");
  ChipDriver& drv = s.driver();
  CosimReport rep;
  rep.info = drv.info();
  const ChipInfo& info = rep.info;
  check_fits_array(map, info.width, info.height, "--map");
  const EmulatedChipOptions& co = s.options();
  const double full = std::ldexp(1.0, static_cast<int>(info.adc_bits));
  std::vector<CellKind> obstacles;
  if (req.mix != BoundaryMix::Neumann) obstacles.push_back(CellKind::DirichletObstacle);
  if (req.mix != BoundaryMix::Dirichlet) obstacles.push_back(CellKind::NeumannObstacle);

  double worst_margin = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> ref_per;
  // the cells scored: free cells of a component that holds a goal (4-connected, non-periodic)
  const std::vector<char> scored = reachable_from(map, cells_of_kind(map, CellKind::Goal));
  for (CellKind obs : obstacles) {
    Grid g = map;
    g.set_obstacle_kind(obs);
    const std::vector<CellKind> cells = place_on_array(g, info.width, info.height);
    CosimSettle st;
    st.obstacle = obs;
    st.bound = settle_bound(cells, info.width, info.height, s.spec(), info.adc_bits);
    st.settle_cycles = settle_cycles_for(st.bound, co.settle_cycles, co.settle_margin);
    drv.program(cells);
    drv.settle(st.settle_cycles);
    const double t_irq_s = s.chip().sim_time_s();
    rep.settle_cycles += st.settle_cycles;
    const auto mw = static_cast<unsigned>(map.shape().extent(0)),
               mh = static_cast<unsigned>(map.shape().extent(1));
    const std::uint64_t c_burst = s.chip().cycles();
    st.codes = drv.burst(0, 0, mw - 1, mh - 1);
    st.readout_cycles = s.chip().cycles() - c_burst;
    const std::vector<std::uint32_t>& codes = st.codes;
    // the emulator on its own: when is the array within half an LSB of its DC state?
    const double lsb_v = s.v_high_volt() / full;
    const double t_alone_s = s.chip().standalone_settling_time_s(0.5 * lsb_v, t_irq_s + 1e-3);
    const std::vector<double> phi = reference_phi(cells, info.width, info.height);
    for (Index c = 0; c < map.size(); ++c) {
      if (!scored[static_cast<std::size_t>(c)] || is_blocked(map[c])) continue;
      const double p = phi[static_cast<std::size_t>(array_node(map, c, info.width))];
      const auto code = static_cast<double>(codes[static_cast<std::size_t>(c)]);
      st.max_lsb_error = std::max(st.max_lsb_error, std::abs(code + 0.5 - full * p));
      const double ideal = std::min(full - 1.0, std::floor(full * p));
      st.max_code_error = std::max(st.max_code_error, std::abs(code - ideal));
    }
    rep.max_lsb_error = std::max(rep.max_lsb_error, st.max_lsb_error);
    rep.max_code_error = std::max(rep.max_code_error, st.max_code_error);
    // times from the last configuration change (program()'s APPLY): the array settles from
    // there, the driver's settle ends with the interrupt
    const double t_settle_start_s = s.chip().engine().config_log().changes.back().t_s;
    st.settle_s = t_irq_s - t_settle_start_s;
    st.emulator_half_lsb_s = t_alone_s - t_settle_start_s;
    if (!std::isnan(t_alone_s))
      worst_margin = std::min(worst_margin, st.settle_s / std::max(st.emulator_half_lsb_s, 1e-18));
    rep.settles.push_back(std::move(st));
    ref_per.push_back(phi);
  }
  // the host's superposition k phi_D + (1 - k) phi_N (eq. 9) against the reference's
  rep.mixed_lsb_error = std::numeric_limits<double>::quiet_NaN();
  if (req.mix == BoundaryMix::Mixed) {
    rep.mixed_lsb_error = 0.0;
    for (Index c = 0; c < map.size(); ++c) {
      if (!scored[static_cast<std::size_t>(c)] || is_blocked(map[c])) continue;
      const auto a = static_cast<std::size_t>(array_node(map, c, info.width));
      const auto i = static_cast<std::size_t>(c);
      const double chip_phi =
          (req.k * (rep.settles[0].codes[i] + 0.5) + (1.0 - req.k) * (rep.settles[1].codes[i] + 0.5)) / full;
      const double ref = req.k * ref_per[0][a] + (1.0 - req.k) * ref_per[1][a];
      rep.mixed_lsb_error = std::max(rep.mixed_lsb_error, full * std::abs(chip_phi - ref));
    }
  }
  rep.settle_vs_emulator_ratio =
      std::isinf(worst_margin) ? std::numeric_limits<double>::quiet_NaN() : worst_margin;
  rep.cycles = s.chip().cycles();
  rep.sim_time_s = s.chip().sim_time_s();
  rep.transfers = drv.transfers();
  return rep;
}

}  // namespace hfgrid
