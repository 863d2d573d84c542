#include "scoreboard.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <map>
#include <sstream>

#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/cosim/dac_mapping.h"
#include "hfgrid/emulator/emulator.h"

namespace hfgrid::tb {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
}  // namespace

std::vector<char> scored_cells(const Grid& grid) {
  const Index n = grid.size();
  std::vector<char> reach(uz(n), 0);
  std::deque<Index> queue;
  auto seed = [&](Index c) {
    if (!reach[uz(c)] && grid[c] != CellKind::NeumannObstacle) reach[uz(c)] = 1, queue.push_back(c);
  };
  for (Index c = 0; c < n; ++c) {
    bool border = false;
    for (int a = 0; a < grid.dims(); ++a)
      for (int d : {-1, 1}) border = border || grid.shape().neighbor(c, a, d) < 0;
    if (is_clamped(grid[c]) || border) seed(c);  // a clamp, or a channel to the ring
  }
  while (!queue.empty()) {
    const Index c = queue.front();
    queue.pop_front();
    for (int a = 0; a < grid.dims(); ++a)
      for (int d : {-1, 1}) {
        const Index nb = grid.shape().neighbor(c, a, d);
        if (nb >= 0) seed(nb);
      }
  }
  return reach;
}

LsbErrors lsb_errors(const std::vector<std::uint32_t>& chip, const std::vector<std::uint32_t>& ref,
                     const std::vector<char>& scored) {
  LsbErrors e;
  for (std::size_t i = 0; i < chip.size() && i < ref.size(); ++i)
    if (scored[i]) e.diff.push_back(static_cast<long>(chip[i]) - static_cast<long>(ref[i]));
  return e;
}

long LsbErrors::max_abs() const {
  long m = 0;
  for (long d : diff) m = std::max(m, std::labs(d));
  return m;
}

double LsbErrors::mean() const {
  double s = 0.0;
  for (long d : diff) s += static_cast<double>(d);
  return diff.empty() ? 0.0 : s / static_cast<double>(diff.size());
}

double LsbErrors::rms() const {
  double s = 0.0;
  for (long d : diff) s += static_cast<double>(d) * static_cast<double>(d);
  return diff.empty() ? 0.0 : std::sqrt(s / static_cast<double>(diff.size()));
}

long LsbErrors::abs_quantile(double q) const {
  if (diff.empty()) return 0;
  std::vector<long> a;
  a.reserve(diff.size());
  for (long d : diff) a.push_back(std::labs(d));
  std::sort(a.begin(), a.end());
  const std::size_t k =
      std::min(a.size() - 1,
               static_cast<std::size_t>(std::ceil(q * static_cast<double>(a.size()))) - (q > 0.0 ? 1 : 0));
  return a[k];
}

std::string LsbErrors::summary() const {
  std::map<long, std::size_t> hist;
  for (long d : diff) ++hist[d];
  std::ostringstream os;
  os.precision(3);
  os << "n=" << diff.size() << " max|e|=" << max_abs() << " mean=" << mean() << " rms=" << rms()
     << " p99|e|=" << abs_quantile(0.99) << " | histogram (LSB:count)";
  for (const auto& [d, count] : hist) os << " " << (d > 0 ? "+" : "") << d << ":" << count;
  return os.str();
}

std::vector<std::uint32_t> reference_codes_cholmod(const Grid& grid, double v_high_volt, unsigned adc_bits) {
  const FieldResult r = compute_field(grid, BoundaryMix::Given, 1.0, Method::Cholmod);
  if (!r.report) throw Error("CHOLMOD reference: " + r.report.reason);
  std::vector<std::uint32_t> codes(uz(grid.size()));
  for (Index c = 0; c < grid.size(); ++c)
    codes[uz(c)] = cosim::ideal_adc_code(r.field.phi(c) * v_high_volt, v_high_volt, adc_bits);
  return codes;
}

std::vector<std::uint32_t> reference_codes_emulator(const Grid& grid, unsigned gate_code, unsigned clamp_code,
                                                    const emulator::EmulatorParams& params, unsigned adc_bits,
                                                    double tol_volt, std::vector<double>* volts) {
  cosim::ConfigLog log;
  log.width = static_cast<unsigned>(grid.shape().extent(0));
  log.height = static_cast<unsigned>(grid.shape().extent(1));
  log.changes.push_back(
      {0.0, cosim::cell_changes(Grid(grid.shape(), CellKind::Free), grid), gate_code, clamp_code});
  emulator::Emulator e = cosim::AnalogEngine::replay(log, params, 0.0);
  const emulator::SettleResult s = e.run_until_settled(tol_volt, 1e-2);
  if (!s.settled) throw Error("emulator reference: not settled within 10 ms");
  const std::vector<double> v = e.voltages();
  const double v_high = cosim::clamp_dac_volt(params, clamp_code);
  std::vector<std::uint32_t> codes(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) codes[i] = cosim::ideal_adc_code(v[i], v_high, adc_bits);
  if (volts != nullptr) *volts = v;
  return codes;
}

double replay_max_diff_volt(const cosim::ConfigLog& log, const std::vector<cosim::SampleRecord>& samples,
                            const emulator::EmulatorParams& params, std::size_t* compared) {
  const double t_last = log.changes.back().t_s;
  emulator::Emulator e = cosim::AnalogEngine::replay(log, params, t_last);
  double worst = 0.0;
  std::size_t n = 0;
  for (const cosim::SampleRecord& s : samples) {
    if (s.t_s < t_last) continue;
    e.advance_to(s.t_s);
    worst = std::max(worst, std::fabs(e.voltage(s.node) - s.v_node_volt));
    ++n;
  }
  if (compared != nullptr) *compared = n;
  return worst;
}

}  // namespace hfgrid::tb
