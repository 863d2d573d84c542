// The emulator against ngspice (Debian's ngspice, `ngspice -b`) on the netlist it exports:
// node voltages at ngspice's time points within 1 mV, settling times within 1%, and the DC
// operating point against ngspice's .op.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "hfgrid/core/process.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/emulator/spice_export.h"
#include "private_temp.h"
#include "test_util.h"

namespace hfgrid::emulator {
namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

struct NgspiceRun {
  std::vector<double> t_s;
  std::vector<std::vector<double>> v;  // [time][cell]
  std::vector<double> op;              // [cell]
};

NgspiceRun run_ngspice(const Network& net, const std::vector<double>& v0, double t_stop_s, int points,
                       const std::string& name) {
  const std::string dir = test::process_temp_dir().string();
  const std::string cir = dir + "/" + name + ".cir", raw = dir + "/" + name + ".raw",
                    log = dir + "/" + name + ".log";
  SpiceOptions so;
  so.t_stop_s = t_stop_s;
  so.t_step_s = t_stop_s / points;
  write_spice_netlist(cir, net, v0, so);
  std::remove(raw.c_str());
  ProcessOptions po;
  po.search_path = true;
  po.output_file = log;
  const ProcessResult rc = run_process({"ngspice", "-b", "-r", raw, cir}, po);
  EXPECT_TRUE(rc.ok()) << "ngspice failed (" << rc.describe() << "), see " << log;
  const std::vector<SpicePlot> plots = read_spice_raw(raw);
  NgspiceRun out;
  const Index cells = net.shape().size();
  auto column = [&](const SpicePlot& pl, Index c) { return pl.find("v(" + spice_node(net, c) + ")"); };
  for (const auto& pl : plots) {
    const bool tran = pl.name.find("Transient") != std::string::npos;
    const bool op = pl.name.find("Operating") != std::string::npos;
    if (!tran && !op) continue;
    std::vector<int> col(uz(cells));
    for (Index c = 0; c < cells; ++c) col[uz(c)] = net.state_of_cell(c) >= 0 ? column(pl, c) : -1;
    const int tcol = pl.find("time");
    for (const auto& pt : pl.points) {
      std::vector<double> v(uz(cells));
      for (Index c = 0; c < cells; ++c)
        v[uz(c)] = col[uz(c)] >= 0 ? pt[uz(col[uz(c)])] : net.clamp_voltage(c);
      if (op) {
        out.op = v;
      } else {
        out.t_s.push_back(pt[uz(tcol)]);
        out.v.push_back(std::move(v));
      }
    }
  }
  return out;
}

/// Settling time from sampled data: the last crossing of max |v - v_DC| through tol (linear
/// interpolation between ngspice's points).
double sampled_settling_s(const NgspiceRun& r, double tol) {
  std::vector<double> e(r.t_s.size(), 0.0);
  for (std::size_t k = 0; k < e.size(); ++k)
    for (std::size_t c = 0; c < r.op.size(); ++c) e[k] = std::max(e[k], std::fabs(r.v[k][c] - r.op[c]));
  std::size_t last = e.size();
  for (std::size_t k = 0; k < e.size(); ++k)
    if (e[k] > tol) last = k;
  if (last == e.size()) return r.t_s.front();
  if (last + 1 == e.size()) return INFINITY;
  return r.t_s[last] + (r.t_s[last + 1] - r.t_s[last]) * (e[last] - tol) / (e[last] - e[last + 1]);
}

void compare_with_ngspice(const Grid& g, const EmulatorParams& p, const std::string& name,
                          double op_tol_volt) {
  const double tol = 1e-3;
  double ts = 0.0;
  {
    Emulator emu(g, p);
    const SettleResult r = emu.run_until_settled(tol, 1.0);
    ASSERT_TRUE(r.settled);
    ts = r.settling_time_s;
  }
  Emulator emu(g, p);
  const std::vector<double> v0 = emu.voltages();
  const NgspiceRun ng = run_ngspice(emu.network(), v0, 1.25 * ts, 1500, name);
  ASSERT_GT(ng.t_s.size(), 100u);
  ASSERT_EQ(ng.op.size(), uz(g.size()));
  // DC operating point against ngspice's .op.
  const std::vector<double>& dc = emu.dc_voltages();
  double op_err = 0.0;
  for (Index c = 0; c < g.size(); ++c) op_err = std::max(op_err, std::fabs(dc[uz(c)] - ng.op[uz(c)]));
  EXPECT_LE(op_err, op_tol_volt) << name;
  // Node voltages at ngspice's own time points.
  double worst = 0.0, worst_t = 0.0;
  for (std::size_t k = 0; k < ng.t_s.size(); ++k) {
    if (ng.t_s[k] > emu.time_s()) emu.advance_to(ng.t_s[k]);
    const std::vector<double> v = emu.voltages();
    for (Index c = 0; c < g.size(); ++c) {
      const double d = std::fabs(v[uz(c)] - ng.v[k][uz(c)]);
      if (d > worst) worst = d, worst_t = ng.t_s[k];
    }
  }
  EXPECT_LE(worst, 1e-3) << name << ": worst difference at t = " << worst_t << " s";
  const double ts_ng = sampled_settling_s(ng, tol);
  EXPECT_NEAR(ts / ts_ng, 1.0, 0.01) << name << ": emulator " << ts << " s, ngspice " << ts_ng << " s";
  std::printf("[ %s ] settling %.6g s (ngspice %.6g s), max |dv| %.3g V, |dc - op| %.3g V\n", name.c_str(),
              ts, ts_ng, worst, op_err);
}

TEST(EmulatorVsNgspice, Linear16WithObstaclesAndSwitches) {
  const Grid g = test::random_grid({16, 16}, {false, false}, 0.12, 3, CellKind::DirichletObstacle, 1);
  EmulatorParams p;
  compare_with_ngspice(g, p, "lin16", 1e-6);
}

TEST(EmulatorVsNgspice, Linear32Process65nm) {
  Grid g{GridShape({32, 32})};
  g.set(Coord{9, 21}, CellKind::Goal);
  for (Index y = 4; y < 28; ++y) g.set(Coord{16, y}, CellKind::NeumannObstacle);
  EmulatorParams p;
  p.process = process_preset("65nm");
  compare_with_ngspice(g, p, "lin32", 1e-6);
}

TEST(EmulatorVsNgspice, Mosfet16MismatchLeakageNeumann) {
  const Grid g = test::random_grid({16, 16}, {false, false}, 0.15, 8, CellKind::NeumannObstacle, 1);
  EmulatorParams p;
  p.model = ChannelModel::Mosfet;
  p.mismatch_seed = 1234;
  p.leakage = true;
  p.process.g_off_siemens = 2e-6;  // strong enough that the leaks act within a few RC
  // The node topology: with the rail topology and leakage the first 20 ps differ by up to
  // 1.8 mV (the emulator above ngspice at the corners, whose channels run to the V_high rail),
  // though each alone (rail without leakage, RailTopologyLinearAndMosfetWithMismatch; leakage
  // with the node topology, here) agrees within 0.7 mV; docs/analog-model.md, "Clamp topology".
  p.clamp_topology = ClampTopology::Node;
  compare_with_ngspice(g, p, "mos16", 1e-5);
}

// The rail clamp topology (docs/analog-model.md): channels at obstacles and goals end at the
// supply rails in the netlist too; linear and MOSFET, with switches and mismatch.
TEST(EmulatorVsNgspice, RailTopologyLinearAndMosfetWithMismatch) {
  const Grid g = test::random_grid({16, 16}, {false, false}, 0.12, 3, CellKind::DirichletObstacle, 1);
  for (const ChannelModel model : {ChannelModel::Linear, ChannelModel::Mosfet}) {
    EmulatorParams p;
    p.clamp_topology = ClampTopology::Rail;
    p.model = model;
    if (model == ChannelModel::Mosfet) p.mismatch_seed = 99;
    compare_with_ngspice(g, p, model == ChannelModel::Linear ? "rail16" : "railmos16",
                         model == ChannelModel::Linear ? 1e-6 : 1e-5);
  }
}

TEST(EmulatorVsNgspice, Mosfet32IdealClamps) {
  Grid g{GridShape({32, 32})};
  g.set(Coord{20, 12}, CellKind::Goal);
  for (Index x = 5; x < 25; ++x) g.set(Coord{x, 18}, CellKind::DirichletObstacle);
  EmulatorParams p;
  p.model = ChannelModel::Mosfet;
  p.ideal_clamps = true;
  compare_with_ngspice(g, p, "mos32", 1e-5);
}

}  // namespace
}  // namespace hfgrid::emulator
