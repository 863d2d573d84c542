// One sweep run: settle, read out, measure (see sweep_run.h).
#include "hfgrid/sweep/sweep_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "hfgrid/core/error.h"
#include "hfgrid/core/grid_algorithms.h"
#include "hfgrid/core/hash.h"
#include "hfgrid/core/stopwatch.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::sweep {

namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

bool enterable(CellKind k) { return k == CellKind::Free || k == CellKind::Goal; }

/// The enterable neighbours of a 2-D cell in ascending linear index (the descent unit's DIR
/// order 0..3: (x, y-1), (x-1, y), (x+1, y), (x, y+1)); -1 where none.
std::array<Index, 4> neighbours(const Grid& g, Index c) {
  const GridShape& s = g.shape();
  std::array<Index, 4> nb = {s.neighbor(c, 1, -1), s.neighbor(c, 0, -1), s.neighbor(c, 0, +1),
                             s.neighbor(c, 1, +1)};
  for (Index& x : nb)
    if (x >= 0 && !enterable(g[x])) x = -1;
  return nb;
}

}  // namespace

double tau1_theory_s(Index n, double r_ohm, double c_farad) {
  const double q = M_PI / (2.0 * static_cast<double>(n + 1));
  return r_ohm * c_farad / (8.0 * std::sin(q) * std::sin(q));
}

double settle_theory_s(Index n, double r_ohm, double c_farad, double v_high_volt, double eps_volt) {
  const double np1 = static_cast<double>(n + 1);
  const double q = M_PI / (2.0 * np1);
  const double s = 1.0 / std::tan(q);  // sum_x sin(pi x / (N+1)) = cot(pi / 2(N+1))
  const double a11 = (2.0 / np1) * (2.0 / np1) * s * s;
  double m = 0.0;
  for (Index x = 1; x <= n; ++x) m = std::max(m, std::sin(M_PI * static_cast<double>(x) / np1));
  return tau1_theory_s(n, r_ohm, c_farad) * std::log(a11 * m * m * v_high_volt / eps_volt);
}

std::vector<double> quantise(const std::vector<double>& v, double v_high_volt, int bits) {
  const double full = std::ldexp(1.0, bits);  // 2^B codes
  std::vector<double> codes(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    codes[i] = std::clamp(std::floor(v[i] / v_high_volt * full), 0.0, full - 1.0);
  return codes;
}

std::vector<char> reachable_from_goals(const Grid& g) {
  const std::vector<Index> goals = cells_of_kind(g, CellKind::Goal);
  std::vector<char> reach =
      reachable_from(g.shape(), goals, [&g](Index c) { return g[c] == CellKind::Free; });
  for (Index c : goals) reach[uz(c)] = 0;  // the goals themselves are not counted
  return reach;
}

DescentValidity descent_validity(const Grid& g, const std::vector<double>& codes) {
  if (g.dims() != 2) throw InputError("descent_validity: 2-D grids only");
  const std::vector<char> reach = reachable_from_goals(g);
  // 0 unknown, 1 reaches a goal, 2 does not. Codes strictly decrease along a walk: no cycles.
  std::vector<char> state(uz(g.size()), 0);
  for (Index c = 0; c < g.size(); ++c)
    if (g[c] == CellKind::Goal) state[uz(c)] = 1;
  DescentValidity out;
  std::vector<Index> path;
  for (Index s = 0; s < g.size(); ++s) {
    if (!reach[uz(s)]) continue;
    ++out.reachable;
    {
      bool lower = false;
      for (Index nb : neighbours(g, s))
        if (nb >= 0 && codes[uz(nb)] < codes[uz(s)]) lower = true;
      if (!lower) ++out.stuck;
    }
    path.clear();
    Index c = s;
    char result = 0;
    while (true) {
      if (state[uz(c)] != 0) {
        result = state[uz(c)];
        break;
      }
      path.push_back(c);
      Index best = -1;
      double best_code = codes[uz(c)];
      for (Index nb : neighbours(g, c))
        if (nb >= 0 && codes[uz(nb)] < best_code) best = nb, best_code = codes[uz(nb)];
      if (best < 0) {
        result = 2;
        break;
      }
      c = best;
    }
    for (Index p : path) state[uz(p)] = result;
    if (result == 1) ++out.valid;
  }
  if (out.reachable > 0)
    out.percent = 100.0 * static_cast<double>(out.valid) / static_cast<double>(out.reachable);
  return out;
}

std::vector<double> descent_drops(const Grid& g, const std::vector<double>& v,
                                  const std::vector<char>& reach) {
  std::vector<double> drops;
  for (Index c = 0; c < g.size(); ++c) {
    if (!reach[uz(c)]) continue;
    double drop = -std::numeric_limits<double>::infinity();
    for (Index nb : neighbours(g, c))
      if (nb >= 0) drop = std::max(drop, v[uz(c)] - v[uz(nb)]);
    drops.push_back(drop);
  }
  return drops;
}

double guaranteed_validity_percent(const Grid& g, const std::vector<double>& v, double lsb, double delta) {
  const std::vector<char> reach = reachable_from_goals(g);
  std::vector<Index> order;
  for (Index c = 0; c < g.size(); ++c)
    if (reach[uz(c)]) order.push_back(c);
  if (order.empty()) return -1.0;
  // Ascending DC voltage: every neighbour a descent may choose lies strictly below (see the header).
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return v[uz(a)] < v[uz(b)]; });
  std::vector<char> safe(uz(g.size()), 0);
  for (Index c = 0; c < g.size(); ++c)
    if (g[c] == CellKind::Goal) safe[uz(c)] = 1;
  const double margin = lsb + 2.0 * delta;
  Index count = 0;
  for (Index c : order) {
    double best = std::numeric_limits<double>::infinity();
    for (Index nb : neighbours(g, c))
      if (nb >= 0) best = std::min(best, v[uz(nb)]);
    bool ok = v[uz(c)] - best > margin && v[uz(c)] > lsb + delta;
    for (Index nb : neighbours(g, c))
      if (ok && nb >= 0 && v[uz(nb)] <= best + margin) ok = safe[uz(nb)] != 0;
    safe[uz(c)] = ok;
    count += ok;
  }
  return 100.0 * static_cast<double>(count) / static_cast<double>(order.size());
}

double min_descent_drop(const Grid& g, const std::vector<double>& v, const std::vector<char>& reach) {
  const std::vector<double> d = descent_drops(g, v, reach);
  return d.empty() ? std::numeric_limits<double>::infinity() : *std::min_element(d.begin(), d.end());
}

Grid run_grid(const RunSpec& run, CellKind obstacle) {
  Grid g = build_map(run.map, run.n);
  const Index goal = choose_goal(g, run.goal);
  g.set_obstacle_kind(obstacle);
  if (goal >= 0) g[goal] = CellKind::Goal;
  return g;
}

std::string bits_group_key(const RunSpec& run, const SweepSettings& settings) {
  RunSpec r = run;
  r.adc_bits = 0;
  return hash_hex(canonical_text(r, settings));
}

std::vector<FieldPart> field_parts(const RunSpec& run) {
  if (run.boundary == BoundaryMix::Mixed)
    return {{CellKind::DirichletObstacle, run.k}, {CellKind::NeumannObstacle, 1.0 - run.k}};
  return {
      {run.boundary == BoundaryMix::Neumann ? CellKind::NeumannObstacle : CellKind::DirichletObstacle, 1.0}};
}

RunResult nominal_result(const RunSpec& run, const SweepSettings& settings) {
  using namespace emulator;
  const EmulatorParams p = emulator_params(run, settings);
  const double v_high = p.process.v_high_volt;
  // The channel is sized for the preset's R_on at the preset's gate voltage (channel_w_um); at
  // the run's gate voltage its conductance is KP (W/L) V_ov(V_gate) (level-1 linear region at
  // Vds = 0, Shichman & Hodges 1968; docs/analog-model.md, "Channel models").
  const double w_um = channel_w_um(p.process, p.body_effect);
  const double vov = mid_overdrive_volt(p.process, p.body_effect, run.v_gate_volt);
  RunResult r;
  r.r_on_ohm = p.process.l_um / (p.process.kp_amp_per_volt2 * w_um * vov);
  r.lsb_volt = v_high / std::ldexp(1.0, run.adc_bits);
  r.settle_tol_volt = r.lsb_volt / 2.0;
  r.tau1_theory_s = tau1_theory_s(run.n, r.r_on_ohm, run.c_node_farad);
  r.settle_theory_s = settle_theory_s(run.n, r.r_on_ohm, run.c_node_farad, v_high, r.settle_tol_volt);
  r.settled = true;
  return r;
}

void measure_readout(const RunSpec& run, const Grid& topo, const std::vector<double>& codes,
                     const std::vector<double>& v_dc, RunResult& r) {
  const std::vector<char> reach = reachable_from_goals(topo);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> drops =
      run.goal != GoalPlacement::None ? descent_drops(topo, v_dc, reach) : std::vector<double>{};
  const double min_drop = drops.empty() ? nan : *std::min_element(drops.begin(), drops.end());
  double p10 = nan;
  if (!drops.empty()) {
    const auto k = static_cast<std::ptrdiff_t>(drops.size() / 10);
    std::nth_element(drops.begin(), drops.begin() + k, drops.end());
    p10 = drops[static_cast<std::size_t>(k)];
  }
  if (!r.settled) r.status = "not_settled";
  r.free_cells = topo.count(CellKind::Free);
  r.min_drop_volt = min_drop;
  r.min_drop_lsb = min_drop / r.lsb_volt;
  r.drop_p10_volt = p10;
  if (run.goal != GoalPlacement::None) {
    const DescentValidity dv = descent_validity(topo, codes);
    r.reachable_cells = dv.reachable;
    r.valid_cells = dv.valid;
    r.stuck_cells = dv.stuck;
    r.validity_percent = dv.percent;
  }
}

std::uint64_t readout_noise_seed(const RunSpec& run, const SweepSettings& settings) {
  return settings.noise_seed * 0x9e3779b97f4a7c15ULL ^ fnv1a64(canonical_text(run, settings));
}

RunResult execute_run(const RunSpec& run, const SweepSettings& settings) {
  return execute_runs({run}, settings).at(0);
}

std::vector<RunResult> execute_runs(const std::vector<RunSpec>& runs, const SweepSettings& settings) {
  using namespace emulator;
  const auto wall0 = SteadyClock::now();
  auto wall = [&] { return seconds_since(wall0); };
  std::vector<RunResult> res(runs.size());
  if (runs.empty()) return res;
  // Loosest tolerance (fewest bits) first.
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return runs[a].adc_bits < runs[b].adc_bits; });
  const RunSpec& run = runs[order[0]];
  try {
    for (const RunSpec& r : runs)
      if (bits_group_key(r, settings) != bits_group_key(run, settings))
        throw InputError("execute_runs: the runs differ in more than adc_bits");
    if (run.adc != AdcPath::Ideal) throw InputError("execute_runs: adc = cosim runs run in a child process");
    const EmulatorParams p = emulator_params(run, settings);
    const double v_high = p.process.v_high_volt;
    for (std::size_t i = 0; i < runs.size(); ++i) res[i] = nominal_result(runs[i], settings);

    const std::vector<FieldPart> parts = field_parts(run);

    const Grid topo = run_grid(run, CellKind::DirichletObstacle);
    const std::size_t cells = uz(topo.size());
    std::vector<std::vector<double>> codes(runs.size(), std::vector<double>(cells, 0.0));
    std::vector<double> v_dc(cells, 0.0);
    for (std::size_t pi = 0; pi < parts.size(); ++pi) {
      const Grid g = run_grid(run, parts[pi].obstacle);
      auto fresh = [&] {
        auto e = std::make_unique<Emulator>(g, p);
        if (run.v_gate_volt != p.process.v_gate_volt) e->set_gate_voltage(run.v_gate_volt);
        return e;
      };
      auto emu = fresh();
      bool capped = false;  // an earlier (looser) stage hit t_max: every tighter one would too
      for (std::size_t oi = 0; oi < order.size(); ++oi) {
        const std::size_t i = order[oi];
        RunResult& r = res[i];
        double t_s = emu->time_s();
        if (!capped) {
          // Already within this tolerance: its crossing lies in the past; settle a fresh array.
          if (emu->time_s() > 0.0 && emu->max_error_to_dc() <= r.settle_tol_volt) emu = fresh();
          const SettleResult s = emu->run_until_settled(r.settle_tol_volt, settings.t_max_s);
          capped = !s.settled;
          t_s = s.settled ? s.settling_time_s : s.t_end_s;
        }
        r.settled = r.settled && !capped;
        // The array's clock starts at 0 for every part: a mixed field is two settles in sequence.
        r.settling_time_s += t_s;
        r.steps += emu->stats().steps;
        // The kT/C seed is the run's own (its canonical text), so every run draws its own noise.
        const std::uint64_t noise_seed = readout_noise_seed(runs[i], settings);
        const std::vector<double> read = settings.kt_c_noise ? emu->sample(noise_seed + pi) : emu->voltages();
        // eq. (9) of Connolly & Grupen 1993 on the read-out codes: phi = k phi_D + (1 - k) phi_N.
        const std::vector<double> q = quantise(read, v_high, runs[i].adc_bits);
        for (std::size_t c = 0; c < cells; ++c) codes[i][c] += parts[pi].weight * q[c];
        r.wall_s = wall();
      }
      const std::vector<double>& dc = emu->dc_voltages();
      for (std::size_t c = 0; c < cells; ++c) v_dc[c] += parts[pi].weight * dc[c];
    }
    for (std::size_t i = 0; i < runs.size(); ++i) measure_readout(runs[i], topo, codes[i], v_dc, res[i]);
  } catch (const std::exception& e) {
    for (RunResult& r : res) {
      r.status = std::string("error: ") + e.what();
      r.wall_s = wall();
    }
  }
  return res;
}

}  // namespace hfgrid::sweep
