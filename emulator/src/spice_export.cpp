#include "hfgrid/emulator/spice_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid::emulator {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
std::string lower(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}
}  // namespace

std::string spice_node(const Network& net, Index cell) {
  if (cell < 0) return "vh";  // the ring
  if (net.state_of_cell(cell) >= 0) return "n" + std::to_string(cell);
  return net.grid()[cell] == CellKind::Goal ? "0" : "vh";
}

void write_spice_netlist(std::ostream& os, const Network& net, const std::vector<double>& v0,
                         const SpiceOptions& o) {
  if (static_cast<Index>(v0.size()) != net.shape().size())
    throw InputError("SPICE export: initial voltages of the wrong size");
  const EmulatorParams& p = net.params();
  const ProcessParams& pr = p.process;
  const bool mos = p.model == ChannelModel::Mosfet;
  os << std::setprecision(12);
  os << "* " << o.title << "\n";
  os << "* grid " << net.shape().to_string() << ", model " << to_string(p.model) << ", process " << pr.name
     << (p.ideal_clamps ? ", ideal clamps" : ", clamp switches") << ", clamp topology "
     << to_string(p.clamp_topology) << (p.mismatch_seed ? ", mismatch" : "") << (p.leakage ? ", leakage" : "")
     << "\n";
  os << "* written by hfgrid (emulator/src/spice_export.cpp); node n<cell> is cell x + W*(y + H*z...)\n";
  const std::vector<char> anchored = net.anchored();
  const bool floating = std::find(anchored.begin(), anchored.end(), 0) != anchored.end();
  os << ".options filetype=" << (o.binary_raw ? "binary" : "ascii") << " reltol=" << o.reltol
     << " vntol=" << o.vntol_volt << " abstol=" << o.abstol_amp
     << " gmin=" << (mos ? pr.gmin_siemens : 1e-12);
  // Floating nodes (no DC path) make ngspice's DC matrix singular; a 1e12 ohm shunt at every
  // node is ngspice's own remedy (rshunt) and moves no anchored node by more than microvolts.
  if (floating) os << " rshunt=1e12";
  os << "\n";
  os << "VH vh 0 DC " << net.v_high_volt() << "\n";
  if (mos) os << "VG vg 0 DC " << net.v_gate_volt() << "\n";
  for (Index s = 0; s < net.states(); ++s) {
    const Index c = net.cell_of_state(s);
    os << "C" << c << " n" << c << " 0 " << net.c_node_farad() << " IC=" << v0[uz(c)] << "\n";
  }
  const double gamma = p.body_effect ? pr.gamma_sqrt_volt : 0.0;
  auto model_card = [&](const std::string& name, double vto) {
    os << ".model " << name << " NMOS (LEVEL=1 VTO=" << vto << " KP=" << pr.kp_amp_per_volt2
       << " GAMMA=" << gamma << " PHI=" << pr.phi_volt << " LAMBDA=" << pr.lambda_per_volt << " IS=0 JS=0)\n";
  };
  if (mos && !p.mismatch_seed) model_card("NCH", pr.vt0_volt);
  const double ut = thermal_voltage(pr);
  // A channel's own terminals: with the rail topology an end at a clamped cell is its rail.
  auto node_name = [&](Index node) {
    if (node < net.states()) return "n" + std::to_string(net.cell_of_state(node));
    return std::string(node == net.ground_node() ? "0" : "vh");
  };
  long k = 0;
  for (const auto& ch : net.channels()) {
    ++k;
    const std::string na = node_name(ch.a), nb = node_name(ch.b);
    if (!ch.on) {
      if (!p.leakage) continue;
      if (!mos) {
        os << "RL" << k << " " << na << " " << nb << " " << 1.0 / pr.g_off_siemens << "\n";
      } else {  // current from nb into na: drawn out of nb
        os << "BL" << k << " " << nb << " " << na << " I=sgn(V(" << nb << "," << na << "))*"
           << pr.g_off_siemens * ut << "*(1-exp(-abs(V(" << nb << "," << na << "))/" << ut << "))\n";
      }
      continue;
    }
    if (!mos) {
      const double g = net.linear_conductance(ch);
      if (g > 0.0) os << "R" << k << " " << na << " " << nb << " " << 1.0 / g << "\n";
      continue;
    }
    std::string model = "NCH";
    if (p.mismatch_seed) {
      model = "NCH" + std::to_string(k);
      model_card(model, pr.vt0_volt + ch.dvt_volt);
    }
    // Symmetric device: ngspice swaps drain and source by voltage, as network.cpp does.
    os << "M" << k << " " << na << " vg " << nb << " 0 " << model << " W=" << net.w_um() << "u L=" << pr.l_um
       << "u\n";
  }
  long j = 0;
  for (const auto& sw : net.switches()) {
    const Index c = net.cell_of_state(sw.node);
    os << "RS" << ++j << " n" << c << " " << (sw.supply == net.ground_node() ? "0" : "vh") << " "
       << pr.r_switch_ohm << "\n";
  }
  if (o.t_stop_s > 0.0) {
    const double step = o.t_step_s > 0.0 ? o.t_step_s : o.t_stop_s / 1000.0;
    const double tmax = o.t_max_step_s > 0.0 ? o.t_max_step_s : step;
    os << ".tran " << step << " " << o.t_stop_s << " 0 " << tmax << " uic\n";
  }
  if (o.op) os << ".op\n";
  os << ".end\n";
}

void write_spice_netlist(const std::string& path, const Network& net, const std::vector<double>& v0,
                         const SpiceOptions& opts) {
  std::ofstream f(path);
  if (!f) throw InputError(where(path, 0, "cannot open for writing"));
  write_spice_netlist(f, net, v0, opts);
  if (!f) throw InputError(where(path, 0, "write failed"));
}

int SpicePlot::find(const std::string& var) const {
  const std::string v = lower(var);
  for (std::size_t i = 0; i < variables.size(); ++i)
    if (lower(variables[i]) == v) return static_cast<int>(i);
  return -1;
}

std::vector<SpicePlot> read_spice_raw(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(where(path, 0, "cannot open ngspice raw file"));
  std::vector<SpicePlot> plots;
  std::string line;
  long ln = 0;
  while (std::getline(f, line)) {
    ++ln;
    if (line.rfind("Plotname:", 0) == 0) {
      plots.emplace_back();
      plots.back().name = line.substr(9);
      plots.back().name.erase(0, plots.back().name.find_first_not_of(" \t"));
      continue;
    }
    if (plots.empty()) continue;
    SpicePlot& pl = plots.back();
    if (line.rfind("No. Variables:", 0) == 0) {
      pl.variables.resize(std::stoul(line.substr(14)));
    } else if (line.rfind("No. Points:", 0) == 0) {
      pl.points.resize(std::stoul(line.substr(11)));
    } else if (line.rfind("Variables:", 0) == 0) {
      for (auto& v : pl.variables) {
        if (!std::getline(f, line)) throw InputError(where(path, ln, "truncated variable list"));
        ++ln;
        std::istringstream is(line);
        int idx;
        std::string type;
        is >> idx >> v >> type;
      }
    } else if (line.rfind("Binary:", 0) == 0) {
      // filetype=binary: No. Points records of No. Variables native doubles each.
      const std::size_t nv = pl.variables.size();
      for (auto& pt : pl.points) {
        pt.resize(nv);
        if (!f.read(reinterpret_cast<char*>(pt.data()), static_cast<std::streamsize>(nv * sizeof(double))))
          throw InputError(where(path, ln, "truncated binary values"));
      }
    } else if (line.rfind("Values:", 0) == 0) {
      // Read points until the next header or the end: "No. Points" may be 0 when ngspice
      // interpolates (.options interp), so it only reserves.
      const std::size_t nv = pl.variables.size();
      const std::size_t expect = pl.points.size();
      pl.points.clear();
      pl.points.reserve(expect);
      std::streampos mark = f.tellg();
      while (std::getline(f, line)) {
        if (line.rfind("Title:", 0) == 0 || line.rfind("Plotname:", 0) == 0) {
          f.seekg(mark);
          break;
        }
        ++ln;
        if (line.find_first_not_of(" \t\r") == std::string::npos) {
          mark = f.tellg();
          continue;
        }
        std::vector<double> pt(nv);
        for (std::size_t v = 0; v < nv; ++v) {
          if (v > 0) {
            if (!std::getline(f, line)) throw InputError(where(path, ln, "truncated values"));
            ++ln;
          }
          std::istringstream is(line);
          if (v == 0) {
            long idx;
            is >> idx;
          }
          if (!(is >> pt[v])) throw InputError(where(path, ln, "not a number: '" + line + "'"));
        }
        pl.points.push_back(std::move(pt));
        mark = f.tellg();
      }
    }
  }
  if (plots.empty()) throw InputError(where(path, 0, "no plot in ngspice raw file"));
  return plots;
}

}  // namespace hfgrid::emulator
