// Plots and growth exponents from a sweep CSV (see sweep_plots.h).
#include "hfgrid/sweep/sweep_plots.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <system_error>

#include "hfgrid/core/error.h"
#include "hfgrid/core/process.h"

namespace hfgrid::sweep {

namespace {

/// The parameter columns a series label may name, with their short forms.
const std::vector<std::pair<std::string, std::string>>& label_columns() {
  static const std::vector<std::pair<std::string, std::string>> cols = {{"n", "N="},
                                                                        {"boundary", ""},
                                                                        {"k", "k="},
                                                                        {"map", ""},
                                                                        {"goal", "goal="},
                                                                        {"process", ""},
                                                                        {"model", ""},
                                                                        {"v_gate_volt", "Vg="},
                                                                        {"c_node_farad", "C="},
                                                                        {"adc_bits", "B="},
                                                                        {"adc", "adc="},
                                                                        {"adcs", "K="},
                                                                        {"a_vt_volt_um", "AVT="},
                                                                        {"mismatch_seed", "mseed="},
                                                                        {"leakage", "leak="},
                                                                        {"clamp_topology", "clamp="},
                                                                        {"complete", "complete="}};
  return cols;
}

std::string strip_seed(const std::string& map) {
  const auto p = map.find(",seed=");
  if (p == std::string::npos) return map;
  const auto e = map.find(')', p);
  return map.substr(0, p) + (e == std::string::npos ? "" : map.substr(e));
}

double to_d(const std::string& s) {
  if (s.empty()) return NAN;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  return end && *end == '\0' ? x : NAN;
}

struct Series {
  std::string title;
  std::map<double, std::vector<double>> points;  // x -> y values (averaged)
};

/// Series keyed by label; y averaged per x (geometric mean when `geometric`).
struct Plot {
  std::string name, xlabel, ylabel, title;
  bool logx = false, logy = false;
  std::map<std::string, Series> series;
  std::vector<std::pair<std::string, double>> hlines;  // constant lines (title, y)
  std::map<std::string, Series> dashed;                // theory lines
  bool geometric = false;
};

/// `s` with every control character (C0 and DEL: newline, carriage return, ...) replaced by '?':
/// text for one line of a script or data file. The config's text is printable already
/// (get_text); a CSV's fields may hold anything.
std::string one_line(const std::string& s) {
  std::string o = s;
  for (char& c : o)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return o;
}

/// Row `i`'s array size N (column `cn`): a CSV may come from elsewhere or be edited, so a value
/// that is not an integer 1..2^31 is bad input naming its line (the header is line 1, row i is
/// line i + 2: read_csv keeps every complete line).
Index row_n(const CsvTable& t, std::size_t i, std::size_t cn) {
  const std::string& s = t.rows[i][cn];
  Index n = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || n < 1 || n > (Index{1} << 31))
    throw InputError(where(t.path, static_cast<long>(i) + 2,
                           "n '" + one_line(s.substr(0, 40)) + "' is not an array size"));
  return n;
}

/// A gnuplot string literal of `s`, on one line (one_line: a line break would end the string and
/// start a command). Without a single quote in `s`: single-quoted, where nothing is special.
/// Otherwise double-quoted with backslash, double quote and backquote escaped: gnuplot runs
/// `command` inside any but single quotes (gnuplot 5.4 manual, "Substitution of system commands
/// in backquotes"), and its 5.4 scanner misreads the doubled '' of single quotes at a string's
/// start or twice in a row ('''' and '''a' are not strings to it).
std::string gp_quote(const std::string& s) {
  const std::string text = one_line(s);
  if (text.find('\'') == std::string::npos) return "'" + text + "'";
  std::string o = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"' || c == '`') o += '\\';
    o += c;
  }
  return o + "\"";
}

/// Runs `gnuplot SCRIPT` in the folder `dir`, without a shell: the script's name is one argument
/// (PATH is searched for gnuplot). Its output goes to this process's stderr.
void run_gnuplot(const std::string& dir, const std::string& script, const std::string& gp_path) {
  const std::string hint = "; is Debian's gnuplot-nox installed? scripts/debian-packages.txt lists it";
  ProcessOptions po;
  po.search_path = true;
  po.working_dir = dir;
  ProcessResult r;
  try {
    r = run_process({"gnuplot", script}, po);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (on " + gp_path + ")" + hint);
  }
  if (!r.ok()) throw Error("gnuplot failed on " + gp_path + " (" + r.describe() + hint + ")");
}

/// A CSV field in quotes (as these files have always been written), its quotes doubled.
std::string quoted_field(const std::string& s) {
  std::string o = "\"";
  for (char c : one_line(s)) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

double average(const std::vector<double>& ys, bool geometric) {
  double s = 0.0;
  for (double y : ys) s += geometric ? std::log(y) : y;
  s /= static_cast<double>(ys.size());
  return geometric ? std::exp(s) : s;
}

std::string write_plot(const Plot& p, const std::string& dir, bool run) {
  const std::filesystem::path d(dir);
  const std::string dat = (d / (p.name + ".dat")).string(), gp = (d / (p.name + ".gp")).string(),
                    png = p.name + ".png";
  std::ofstream data(dat);
  std::ofstream script(gp);
  if (!data || !script) throw Error("cannot write plot files in " + dir);
  data << "# x y (mean over the rows of the series; written by hfgrid sweep)\n";
  script << "# written by hfgrid sweep; run with: cd " << one_line(dir) << " && gnuplot " << p.name << ".gp\n"
         << "set terminal pngcairo size 1100,720 noenhanced font 'sans,10'\n"
         << "set output " << gp_quote(png) << "\n"
         << "set title " << gp_quote(p.title) << "\n"
         << "set xlabel " << gp_quote(p.xlabel) << "\nset ylabel " << gp_quote(p.ylabel) << "\n"
         << "set grid\nset key outside right top\n";
  if (p.logx) script << "set logscale x\n";
  if (p.logy) script << "set logscale y\nset format y '%.0e'\n";
  std::vector<std::string> plots;
  int block = 0;
  auto emit = [&](const Series& s, const std::string& style) {
    if (s.points.empty()) return;
    data << "# " << one_line(s.title) << "\n";
    for (const auto& [x, ys] : s.points) data << x << " " << average(ys, p.geometric) << "\n";
    data << "\n\n";
    plots.push_back(gp_quote(p.name + ".dat") + " index " + std::to_string(block++) + " " + style +
                    " title " + gp_quote(s.title));
  };
  // 8 colours cycle in gnuplot; the point type cycles with a different period, so that no two
  // of the first 56 series look alike.
  for (const auto& [k, s] : p.series)
    emit(s, "with linespoints pt " + std::to_string(block % 7 + 1) + " ps 0.9 lc " +
                std::to_string(block % 8 + 1));
  for (const auto& [k, s] : p.dashed) emit(s, "with lines dt 2 lw 1.5");
  for (const auto& [t, y] : p.hlines)
    plots.push_back(std::to_string(y) + " with lines dt 3 title " + gp_quote(t));
  if (plots.empty()) {
    script << "set label 1 'no data in the CSV for this plot' at graph 0.3, graph 0.5\nplot [0:1] [0:1] NaN "
              "notitle\n";
  } else {
    script << "plot ";
    for (std::size_t i = 0; i < plots.size(); ++i) script << (i ? ", \\\n     " : "") << plots[i];
    script << "\n";
  }
  script.close();
  data.close();
  if (!data || !script) throw Error("cannot write " + dat + " or " + gp);
  if (run) run_gnuplot(dir, p.name + ".gp", gp);
  return (d / png).string();
}

bool row_ok(const CsvTable& t, const std::vector<std::string>& row) {
  return row[t.column("status")].rfind("error", 0) != 0;
}

}  // namespace

std::string series_label(const CsvTable& t, const std::vector<std::string>& row,
                         const std::vector<std::string>& skip, bool drop_seeds) {
  std::string label;
  for (const auto& [col, prefix] : label_columns()) {
    if (std::find(skip.begin(), skip.end(), col) != skip.end()) continue;
    if (drop_seeds && col == "mismatch_seed") continue;
    // (a CSV of an earlier version may lack a column, e.g. adc: it is constant there)
    if (std::find(t.header.begin(), t.header.end(), col) == t.header.end()) continue;
    const std::size_t ci = t.column(col);
    std::set<std::string> values;
    for (const auto& r : t.rows) values.insert(drop_seeds && col == "map" ? strip_seed(r[ci]) : r[ci]);
    if (values.size() < 2) continue;  // constant over the table: not worth a word
    if (col == "v_gate_volt" || col == "c_node_farad") {
      // Determined by the process (its preset) when each process has one value: not a word either.
      std::set<std::pair<std::string, std::string>> pairs;
      std::set<std::string> procs;
      const std::size_t cp = t.column("process");
      for (const auto& r : t.rows) pairs.insert({r[cp], r[ci]}), procs.insert(r[cp]);
      if (pairs.size() == procs.size()) continue;
    }
    std::string v = drop_seeds && col == "map" ? strip_seed(row[ci]) : row[ci];
    if (col == "a_vt_volt_um" && !v.empty()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%gmVum", to_d(v) * 1e3);
      v = buf;
    }
    if (v.empty()) continue;
    label += (label.empty() ? "" : " ") + prefix + v;
  }
  return label.empty() ? "all runs" : label;
}

std::vector<ExponentFit> fit_exponents(const CsvTable& t) {
  const std::size_t cg = t.column("group_key"), cn = t.column("n"), cs = t.column("settling_time_s"),
                    cth = t.column("settle_theory_s"), cset = t.column("settled");
  struct Acc {
    std::string label;
    std::map<Index, std::pair<std::vector<double>, double>> by_n;  // n -> (times, theory)
  };
  std::map<std::string, Acc> groups;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    if (!row_ok(t, r) || r[cset] != "1") continue;
    const double ts = to_d(r[cs]), th = to_d(r[cth]);
    if (!(ts > 0.0) || !(th > 0.0)) continue;
    const Index n = row_n(t, i, cn);
    Acc& a = groups[r[cg]];
    if (a.label.empty()) a.label = series_label(t, r, {"n"}, false);
    auto& slot = a.by_n[n];
    slot.first.push_back(ts);
    slot.second = th;
  }
  std::vector<ExponentFit> out;
  for (const auto& [key, a] : groups) {
    if (a.by_n.size() < 2) continue;
    // Least squares on (log N, log t): p = cov / var (one point per N, the geometric mean).
    std::vector<double> x, y, yt;
    for (const auto& [n, v] : a.by_n) {
      x.push_back(std::log(static_cast<double>(n)));
      y.push_back(std::log(average(v.first, true)));
      yt.push_back(std::log(v.second));
    }
    auto slope = [&](const std::vector<double>& ys, double* r2) {
      const double m = static_cast<double>(x.size());
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / m, my += ys[i] / m;
      double sxy = 0, sxx = 0, syy = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (ys[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (ys[i] - my) * (ys[i] - my);
      }
      if (r2) *r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
      return sxy / sxx;
    };
    ExponentFit f;
    f.label = a.label;
    f.group_key = key;
    f.points = static_cast<int>(x.size());
    f.n_min = a.by_n.begin()->first;
    f.n_max = a.by_n.rbegin()->first;
    f.exponent = slope(y, &f.r2);
    f.theory_exponent = slope(yt, nullptr);
    out.push_back(f);
  }
  std::sort(out.begin(), out.end(),
            [](const ExponentFit& a, const ExponentFit& b) { return a.label < b.label; });
  return out;
}

std::vector<SizeLimit> size_limits(const CsvTable& t, double threshold) {
  const std::size_t cn = t.column("n"), cv = t.column("validity_percent");
  std::map<std::string, std::map<Index, std::vector<double>>> series;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& r = t.rows[i];
    const double v = to_d(r[cv]);
    if (!row_ok(t, r) || !std::isfinite(v)) continue;
    series[series_label(t, r, {"n"}, true)][row_n(t, i, cn)].push_back(v);
  }
  std::vector<SizeLimit> out;
  for (const auto& [label, by_n] : series) {
    SizeLimit s;
    s.label = label;
    s.n_max_tested = by_n.rbegin()->first;
    for (const auto& [n, vs] : by_n) {
      const double v = average(vs, false);
      if (v < threshold) {
        s.n_first_fail = n;
        break;
      }
      s.n_limit = n;
      s.validity_at_limit = v;
    }
    out.push_back(s);
  }
  return out;
}

CsvTable select_rows(const CsvTable& t, const PlotSpec& spec) {
  std::vector<std::size_t> cols;
  for (const WhereClause& cl : spec.where) cols.push_back(t.column(cl.column));
  CsvTable out;
  out.header = t.header;
  out.path = t.path;
  for (const auto& r : t.rows) {
    bool all = true;
    for (std::size_t i = 0; i < spec.where.size() && all; ++i)
      all = std::any_of(spec.where[i].values.begin(), spec.where[i].values.end(),
                        [&](const WhereValue& v) { return v.matches(r[cols[i]]); });
    if (all) out.rows.push_back(r);
  }
  return out;
}

namespace {

/// The series label of a row: the spec's `series` columns, or the varying parameters (auto).
std::string plot_series_label(const CsvTable& t, const std::vector<std::string>& row, const PlotSpec& spec,
                              const std::vector<std::string>& skip) {
  if (spec.series.empty()) return series_label(t, row, skip, true);
  std::string label;
  for (const auto& col : spec.series) {
    std::string prefix;
    for (const auto& [c, pre] : label_columns())
      if (c == col) prefix = pre;
    const std::string v = row[t.column(col)];
    if (!v.empty()) label += (label.empty() ? "" : " ") + prefix + v;
  }
  return label.empty() ? "all runs" : label;
}

Plot make_plot(const CsvTable& t, const PlotSpec& spec) {
  const std::size_t cn = t.column("n"), cs = t.column("settling_time_s"), cth = t.column("settle_theory_s"),
                    cset = t.column("settled"), cb = t.column("adc_bits"), cv = t.column("validity_percent"),
                    ca = t.column("a_vt_volt_um"), cd = t.column("min_drop_volt"), cl = t.column("lsb_volt"),
                    cp10 = t.column("drop_p10_volt"), cproc = t.column("process");
  // The axes of each kind: x label, y label, default title, log-log (with geometric means).
  struct Axes {
    const char *x, *y, *title;
    bool loglog;
  };
  static const std::map<PlotKind, Axes> axes = {
      {PlotKind::SettlingVsN,
       {"N (array side, cells)", "settling time to 1/2 LSB (s)",
        "Settling time vs N (points: measured, settled runs; dashed: empty-grid theory tau1 ln(c "
        "V_high/eps))",
        true}},
      {PlotKind::ValidityVsBits,
       {"ADC bits B", "validity (% of reachable cells whose descent reaches the goal)",
        "Validity vs ADC resolution", false}},
      {PlotKind::ValidityVsMismatch,
       {"A_VT (V um)", "validity (%)", "Validity vs Pelgrom mismatch A_VT", false}},
      {PlotKind::MinDiffVsN,
       {"N (array side, cells)", "smallest neighbouring drop along descent (V)",
        "Smallest neighbouring voltage difference along descent vs N (solid: minimum; dashed: 10th "
        "percentile; "
        "dotted: 1 LSB)",
        true}}};
  const Axes& ax = axes.at(spec.kind);
  Plot p;
  p.name = spec.stem();
  p.xlabel = ax.x;
  p.ylabel = ax.y;
  p.title = ax.title;
  p.logx = p.logy = p.geometric = ax.loglog;
  if (!spec.title.empty()) p.title = spec.title;
  std::set<std::pair<double, std::string>> lsbs;
  for (const auto& r : t.rows) {
    if (!row_ok(t, r)) continue;
    const double n = to_d(r[cn]);
    switch (spec.kind) {
      case PlotKind::SettlingVsN: {
        if (r[cset] != "1" || !(to_d(r[cs]) > 0)) break;
        const std::string l = plot_series_label(t, r, spec, {"n"});
        auto& s = p.series[l];
        s.title = l;
        s.points[n].push_back(to_d(r[cs]));
        const std::string tl =
            "theory " + series_label(t, r,
                                     {"n", "boundary", "k", "map", "goal", "model", "adc", "a_vt_volt_um",
                                      "mismatch_seed", "leakage", "clamp_topology"},
                                     true);
        auto& d = p.dashed[tl];
        d.title = tl;
        d.points[n] = {to_d(r[cth])};
        break;
      }
      case PlotKind::ValidityVsBits:
      case PlotKind::ValidityVsMismatch: {
        const double v = to_d(r[cv]);
        if (!std::isfinite(v)) break;
        const bool bits = spec.kind == PlotKind::ValidityVsBits;
        const std::string l =
            plot_series_label(t, r, spec,
                              bits ? std::vector<std::string>{"adc_bits"}
                                   : std::vector<std::string>{"a_vt_volt_um", "mismatch_seed"});
        p.series[l].title = l;
        p.series[l].points[to_d(r[bits ? cb : ca])].push_back(v);
        break;
      }
      case PlotKind::MinDiffVsN: {
        const std::string l = plot_series_label(t, r, spec, {"n", "adc_bits"});
        const double dv = to_d(r[cd]);
        if (dv > 0) {
          p.series[l].title = l;
          p.series[l].points[n].push_back(dv);
          lsbs.insert({to_d(r[cl]), r[cproc] + " B=" + r[cb]});
        }
        const double p10 = to_d(r[cp10]);
        if (p10 > 0) {
          const std::string lp = l + " (10th percentile)";
          p.dashed[lp].title = lp;
          p.dashed[lp].points[n].push_back(p10);
        }
        break;
      }
    }
  }
  for (const auto& [y, name] : lsbs) p.hlines.push_back({"1 LSB " + name, y});
  return p;
}

}  // namespace

std::vector<std::string> write_plots(const CsvTable& t, const std::string& dir, bool run) {
  return write_plots(t, dir, default_plot_specs(), "", run);
}

std::vector<std::string> write_plots(const CsvTable& t, const std::string& dir,
                                     const std::vector<PlotSpec>& specs, const std::string& config_path,
                                     bool run) {
  std::error_code fs_err;
  if (std::filesystem::create_directories(dir, fs_err), fs_err)
    throw InputError("--plots: cannot create the folder " + dir + ": " + fs_err.message());
  // Every selection first: a plot that selects nothing fails before any file is written.
  std::vector<CsvTable> selected;
  for (const PlotSpec& spec : specs) {
    for (const WhereClause& cl : spec.where)
      if (std::find(t.header.begin(), t.header.end(), cl.column) == t.header.end())
        throw InputError(
            where(config_path, 0,
                  spec.key + ".where." + cl.column + ": the CSV " + t.path + " has no such column"));
    selected.push_back(select_rows(t, spec));
    if (selected.back().rows.empty())
      throw InputError(where(config_path, 0,
                             spec.key + (spec.where.empty() ? "" : ".where") + ": selects none of the " +
                                 std::to_string(t.rows.size()) + " rows of " + t.path +
                                 " (are its runs done? run the sweep without --plots-only)"));
  }
  std::vector<std::string> pngs;
  for (std::size_t i = 0; i < specs.size(); ++i)
    pngs.push_back(write_plot(make_plot(selected[i], specs[i]), dir, run));

  const auto fits = fit_exponents(t);
  std::ofstream ex((std::filesystem::path(dir) / "sweep_exponents.csv").string());
  ex << "series,points,n_min,n_max,exponent,theory_exponent,r2,group_key\n";
  for (const auto& f : fits)
    ex << quoted_field(f.label) << "," << f.points << "," << f.n_min << "," << f.n_max << "," << f.exponent
       << "," << f.theory_exponent << "," << f.r2 << "," << f.group_key << "\n";
  std::ofstream sl((std::filesystem::path(dir) / "sweep_size_limits.csv").string());
  sl << "series,n_limit_validity_ge_99,validity_at_limit,n_first_below,n_max_tested\n";
  for (const auto& l : size_limits(t))
    sl << quoted_field(l.label) << "," << l.n_limit << "," << l.validity_at_limit << "," << l.n_first_fail
       << "," << l.n_max_tested << "\n";
  return pngs;
}

}  // namespace hfgrid::sweep
