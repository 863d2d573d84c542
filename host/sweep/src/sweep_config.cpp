// Sweep configuration: JSON parsing with key paths, expansion, validation, run keys, maps.
#include "hfgrid/sweep/sweep_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "hfgrid/core/error.h"
#include "hfgrid/core/map_generator.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {

namespace {

using json = nlohmann::json;
using emulator::ChannelModel;

/// Largest number of runs one config may expand to (a typo in a list should not start a year-long sweep).
constexpr std::size_t kMaxRuns = 100000;

class Ctx {
 public:
  Ctx(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& jpath, const std::string& what) const {
    throw InputError(where(path_, 0, jpath + ": " + what));
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string (\"" + v.get<std::string>() + "\")";
  if (v.is_array()) return "a list";
  return "an object";
}

void check_keys(const Ctx& c, const json& obj, const std::string& jpath,
                const std::set<std::string>& allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!allowed.count(it.key())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      c.fail(jpath.empty() ? it.key() : jpath + "." + it.key(), "unknown key (allowed here: " + list + ")");
    }
  }
}

const json& require_list(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_array())
    c.fail(jpath, "expected a list (e.g. [" + std::string("...") + "]), got " + type_name(v));
  if (v.empty()) c.fail(jpath, "empty list: a sweep dimension needs at least one value");
  return v;
}

/// A scalar or a list of scalars, as a list.
std::vector<json> scalar_or_list(const Ctx& c, const json& v, const std::string& jpath) {
  if (v.is_array()) {
    if (v.empty()) c.fail(jpath, "empty list: give at least one value");
    return std::vector<json>(v.begin(), v.end());
  }
  return {v};
}

std::int64_t get_int(const Ctx& c, const json& v, const std::string& jpath, std::int64_t lo,
                     std::int64_t hi) {
  if (!(v.is_number_integer() || v.is_number_unsigned()))
    c.fail(jpath, "expected an integer, got " + type_name(v));
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    c.fail(jpath, std::to_string(v.get<std::uint64_t>()) + " is out of range [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo || x > hi)
    c.fail(jpath,
           std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::uint64_t get_seed(const Ctx& c, const json& v, const std::string& jpath) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) {
    if (v.get<std::int64_t>() < 0) c.fail(jpath, "a seed must be >= 0");
    return static_cast<std::uint64_t>(v.get<std::int64_t>());
  }
  c.fail(jpath, "expected a non-negative integer seed, got " + type_name(v));
}

double get_number(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_number()) c.fail(jpath, "expected a number, got " + type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) c.fail(jpath, "must be finite");
  return x;
}

bool get_bool(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_boolean()) c.fail(jpath, "expected true or false, got " + type_name(v));
  return v.get<bool>();
}

std::string get_string(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_string()) c.fail(jpath, "expected a string, got " + type_name(v));
  return v.get<std::string>();
}

/// A number, or "preset" (std::nullopt).
std::optional<double> get_number_or_preset(const Ctx& c, const json& v, const std::string& jpath) {
  if (v.is_string()) {
    if (v.get<std::string>() == "preset") return std::nullopt;
    c.fail(jpath, "expected a number or \"preset\", got " + type_name(v));
  }
  return get_number(c, v, jpath);
}

std::string idx(const std::string& jpath, std::size_t i) { return jpath + "[" + std::to_string(i) + "]"; }

struct BoundaryChoice {
  BoundaryMix mix;
  double k;
};

std::vector<BoundaryChoice> parse_boundaries(const Ctx& c, const json& list, const std::string& jpath) {
  std::vector<BoundaryChoice> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& v = list[i];
    const std::string p = idx(jpath, i);
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s == "dirichlet")
        out.push_back({BoundaryMix::Dirichlet, 1.0});
      else if (s == "neumann")
        out.push_back({BoundaryMix::Neumann, 0.0});
      else if (s == "mixed")
        c.fail(p, "\"mixed\" needs its weight: write {\"type\": \"mixed\", \"k\": 0.5}");
      else
        c.fail(p, "unknown boundary \"" + s +
                      "\" (expected dirichlet, neumann or {\"type\": \"mixed\", \"k\": K})");
    } else if (v.is_object()) {
      check_keys(c, v, p, {"type", "k"});
      if (!v.contains("type")) c.fail(p, "missing key \"type\"");
      const std::string t = get_string(c, v["type"], p + ".type");
      if (t != "mixed") {
        if (t != "dirichlet" && t != "neumann") c.fail(p + ".type", "unknown boundary \"" + t + "\"");
        if (v.contains("k")) c.fail(p + ".k", "k applies to \"mixed\" only");
        out.push_back(
            {t == "dirichlet" ? BoundaryMix::Dirichlet : BoundaryMix::Neumann, t == "dirichlet" ? 1.0 : 0.0});
        continue;
      }
      if (!v.contains("k"))
        c.fail(p, "missing key \"k\" (the eq. (9) weight of the Dirichlet part, in [0, 1])");
      const auto ks = scalar_or_list(c, v["k"], p + ".k");
      for (std::size_t j = 0; j < ks.size(); ++j) {
        const std::string pk = v["k"].is_array() ? idx(p + ".k", j) : p + ".k";
        const double k = get_number(c, ks[j], pk);
        if (k < 0.0 || k > 1.0) c.fail(pk, "k must be in [0, 1]");
        out.push_back({BoundaryMix::Mixed, k});
      }
    } else {
      c.fail(p,
             "expected \"dirichlet\", \"neumann\" or {\"type\": \"mixed\", \"k\": K}, got " + type_name(v));
    }
  }
  return out;
}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<MapSpec> parse_maps(const Ctx& c, const json& list, const std::string& jpath,
                                const std::string& base_dir,
                                std::map<std::string, std::shared_ptr<const Grid>>& street_cache) {
  std::vector<MapSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    json v = list[i];
    const std::string p = idx(jpath, i);
    if (v.is_string()) v = json{{"family", v.get<std::string>()}};
    if (!v.is_object())
      c.fail(p, "expected a map object such as {\"family\": \"empty\"}, got " + type_name(v));
    if (!v.contains("family")) c.fail(p, "missing key \"family\" (empty, random, street or maze)");
    const std::string fam = get_string(c, v["family"], p + ".family");
    if (fam == "empty") {
      check_keys(c, v, p, {"family"});
      out.push_back(MapSpec{});
    } else if (fam == "random") {
      check_keys(c, v, p, {"family", "density", "seed"});
      if (!v.contains("density"))
        c.fail(p, "missing key \"density\" (obstacle probability per cell, [0, 1))");
      const auto ds = scalar_or_list(c, v["density"], p + ".density");
      const auto ss =
          v.contains("seed") ? scalar_or_list(c, v["seed"], p + ".seed") : std::vector<json>{json(1)};
      for (std::size_t a = 0; a < ds.size(); ++a) {
        const std::string pd = v["density"].is_array() ? idx(p + ".density", a) : p + ".density";
        const double d = get_number(c, ds[a], pd);
        if (d < 0.0 || d >= 1.0) c.fail(pd, "density must be in [0, 1)");
        for (std::size_t b = 0; b < ss.size(); ++b) {
          MapSpec m;
          m.family = MapFamily::Random;
          m.density = d;
          m.seed = get_seed(c, ss[b],
                            v.contains("seed") && v["seed"].is_array() ? idx(p + ".seed", b) : p + ".seed");
          out.push_back(m);
        }
      }
    } else if (fam == "maze") {
      check_keys(c, v, p, {"family", "corridor_width", "closed"});
      const bool closed = v.contains("closed") && get_bool(c, v["closed"], p + ".closed");
      if (!v.contains("corridor_width")) c.fail(p, "missing key \"corridor_width\" (cells)");
      const auto ws = scalar_or_list(c, v["corridor_width"], p + ".corridor_width");
      for (std::size_t a = 0; a < ws.size(); ++a) {
        MapSpec m;
        m.family = MapFamily::Maze;
        m.closed = closed;
        m.corridor_width = get_int(
            c, ws[a], v["corridor_width"].is_array() ? idx(p + ".corridor_width", a) : p + ".corridor_width",
            1, kMaxN);
        out.push_back(m);
      }
    } else if (fam == "street") {
      check_keys(c, v, p, {"family", "file"});
      if (!v.contains("file"))
        c.fail(p, "missing key \"file\" (a map file, relative to the config's folder)");
      const auto fs = scalar_or_list(c, v["file"], p + ".file");
      for (std::size_t a = 0; a < fs.size(); ++a) {
        const std::string pf = v["file"].is_array() ? idx(p + ".file", a) : p + ".file";
        const std::string given = get_string(c, fs[a], pf);
        std::filesystem::path fp(given);
        if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
        const std::string resolved = fp.lexically_normal().string();
        if (!std::filesystem::is_regular_file(resolved)) c.fail(pf, "no such map file: " + resolved);
        MapSpec m;
        m.family = MapFamily::Street;
        m.file = resolved;
        m.file_label = fp.filename().string();
        m.file_hash = fnv1a64(read_file_bytes(resolved));
        auto it = street_cache.find(resolved);
        if (it == street_cache.end()) {
          Grid g;
          try {
            g = load_map(resolved);
          } catch (const InputError& e) {
            c.fail(pf, e.what());
          }
          if (g.dims() != 2) c.fail(pf, resolved + " is not a 2-D map");
          it = street_cache.emplace(resolved, std::make_shared<const Grid>(std::move(g))).first;
        }
        m.source = it->second;
        out.push_back(m);
      }
    } else {
      c.fail(p + ".family", "unknown map family \"" + fam + "\" (expected empty, random, street or maze)");
    }
  }
  return out;
}

template <class T, class F>
std::vector<T> parse_list(const Ctx& c, const json& sweep, const std::string& key, std::vector<T> def,
                          F&& one) {
  if (!sweep.contains(key)) return def;
  const std::string jpath = "sweep." + key;
  const json& list = require_list(c, sweep[key], jpath);
  std::vector<T> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(one(list[i], idx(jpath, i)));
  return out;
}

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// The `"plots"` section: syntax only (the selection is checked against the runs afterwards).
std::vector<PlotSpec> parse_plots(const Ctx& c, const json& list) {
  if (!list.is_array()) c.fail("plots", "expected a list of plot objects, got " + type_name(list));
  if (list.empty()) c.fail("plots", "empty list: leave the key out for the default plots");
  std::string kind_list;
  for (const auto& [name, kind] : plot_kinds()) kind_list += (kind_list.empty() ? "" : ", ") + name;
  std::string col_list;
  for (const auto& col : plot_parameter_columns()) col_list += (col_list.empty() ? "" : ", ") + col;
  const auto& csv_cols = csv_columns();
  auto check_column = [&](const std::string& col, const std::string& p) {
    const auto& pc = plot_parameter_columns();
    if (std::find(pc.begin(), pc.end(), col) != pc.end()) return;
    if (std::find(csv_cols.begin(), csv_cols.end(), col) != csv_cols.end())
      c.fail(p, "'" + col + "' is a result column; plots select and group rows by the run's parameters (" +
                    col_list + ")");
    c.fail(p, "unknown column '" + col + "' (parameter columns: " + col_list + ")");
  };
  std::vector<PlotSpec> out;
  std::set<std::string> files;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string p = idx("plots", i);
    const json& v = list[i];
    if (!v.is_object())
      c.fail(p, "expected a plot object such as {\"kind\": \"settling_vs_n\", \"file\": \"a.png\"}, got " +
                    type_name(v));
    check_keys(c, v, p, {"kind", "file", "title", "where", "series"});
    PlotSpec s;
    s.key = p;
    if (!v.contains("kind")) c.fail(p, "missing key \"kind\" (" + kind_list + ")");
    const std::string kind = get_string(c, v["kind"], p + ".kind");
    bool found = false;
    for (const auto& [name, k] : plot_kinds())
      if (name == kind) s.kind = k, found = true;
    if (!found) c.fail(p + ".kind", "unknown plot kind \"" + kind + "\" (expected " + kind_list + ")");
    if (!v.contains("file")) c.fail(p, "missing key \"file\" (the PNG's name in the --plots folder)");
    s.file = get_string(c, v["file"], p + ".file");
    const bool plain = !s.file.empty() && std::all_of(s.file.begin(), s.file.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
    });
    if (!plain || s.file.size() <= 4 || s.file.compare(s.file.size() - 4, 4, ".png") != 0 || s.file[0] == '.')
      c.fail(p + ".file",
             "\"" + s.file + "\" is not a plain PNG file name (letters, digits, _ - ., ending in .png)");
    if (!files.insert(s.file).second)
      c.fail(p + ".file", "\"" + s.file + "\" is written by an earlier plot too");
    if (v.contains("title")) s.title = get_string(c, v["title"], p + ".title");
    if (v.contains("where")) {
      const json& w = v["where"];
      if (!w.is_object())
        c.fail(p + ".where", "expected an object {\"column\": value or [values]}, got " + type_name(w));
      for (auto it = w.begin(); it != w.end(); ++it) {
        const std::string pw = p + ".where." + it.key();
        check_column(it.key(), pw);
        WhereClause cl;
        cl.column = it.key();
        const auto vals = scalar_or_list(c, it.value(), pw);
        for (std::size_t j = 0; j < vals.size(); ++j) {
          const std::string pv = it.value().is_array() ? idx(pw, j) : pw;
          WhereValue wv;
          if (vals[j].is_number()) {
            wv.numeric = true;
            wv.number = get_number(c, vals[j], pv);
          } else if (vals[j].is_string()) {
            wv.text = vals[j].get<std::string>();
          } else if (vals[j].is_boolean()) {
            wv.text = vals[j].get<bool>() ? "1" : "0";  // the CSV writes leakage as 1/0
          } else {
            c.fail(pv, "expected a number, a string or a boolean, got " + type_name(vals[j]));
          }
          cl.values.push_back(wv);
        }
        s.where.push_back(std::move(cl));
      }
    }
    if (v.contains("series")) {
      const json& sl = require_list(c, v["series"], p + ".series");
      for (std::size_t j = 0; j < sl.size(); ++j) {
        const std::string col = get_string(c, sl[j], idx(p + ".series", j));
        check_column(col, idx(p + ".series", j));
        s.series.push_back(col);
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

/// Every `where` value must match some run and every plot's selection must be non-empty: a typo
/// in a filter is reported before the sweep runs, not as an empty figure after it.
void check_plot_selections(const Ctx& c, const SweepConfig& cfg) {
  const auto& cols = csv_columns();
  auto col_index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  std::vector<std::vector<std::string>> rows;
  rows.reserve(cfg.runs.size());
  for (const auto& r : cfg.runs) rows.push_back(csv_row(r, cfg.settings, RunResult{}));
  for (const PlotSpec& s : cfg.plots) {
    for (const WhereClause& cl : s.where) {
      const std::size_t ci = col_index(cl.column);
      for (std::size_t j = 0; j < cl.values.size(); ++j) {
        bool any = false;
        for (const auto& row : rows) any = any || cl.values[j].matches(row[ci]);
        if (any) continue;
        std::set<std::string> present;
        for (const auto& row : rows) present.insert(row[ci].empty() ? "(empty)" : row[ci]);
        std::string list;
        for (const auto& x : present) list += (list.empty() ? "" : ", ") + x;
        c.fail(s.key + ".where." + cl.column + (cl.values.size() > 1 ? "[" + std::to_string(j) + "]" : ""),
               cl.values[j].to_string() + " matches no run of this sweep (values here: " + list + ")");
      }
    }
    bool any = false;
    for (const auto& row : rows) {
      bool all = true;
      for (const WhereClause& cl : s.where) {
        const std::size_t ci = col_index(cl.column);
        all = all && std::any_of(cl.values.begin(), cl.values.end(),
                                 [&](const WhereValue& wv) { return wv.matches(row[ci]); });
      }
      any = any || all;
    }
    if (!any)
      c.fail(s.key + ".where", "selects no run of this sweep (each value matches runs, not all together)");
  }
}

/// A cosim run must be a chip that exists: the built rtl arrays and ADC widths (rtl/, docs/cosim.md),
/// the preset's gate voltage (GATE_DAC code 255), node capacitance and A_VT (the chip's mismatch
/// is the preset's, seeded), no leakage model.
void check_cosim_run(const Ctx& c, const RunSpec& r, const emulator::ProcessParams& pp) {
  const std::string why = "the co-simulated chip (\"adc\": \"cosim\") ";
  if (r.n != 16 && r.n != 64)
    c.fail("sweep.adc", why + "is built for n = 16 and 64 only, not n = " + std::to_string(r.n) +
                            " (put the other sizes in a config with \"adc\": [\"ideal\"])");
  if (r.adc_bits != 8 && r.adc_bits != 10 && r.adc_bits != 12)
    c.fail("sweep.adc", why + "has 8, 10 or 12-bit ADCs, not " + std::to_string(r.adc_bits));
  if (r.v_gate_volt != pp.v_gate_volt || r.c_node_farad != pp.c_node_farad)
    c.fail("sweep.adc", why + "runs at the preset's gate voltage and node capacitance (use \"preset\")");
  if (r.a_vt_volt_um != 0.0 && r.a_vt_volt_um != pp.a_vt_volt_um)
    c.fail("sweep.adc", why + "has the preset's mismatch or none: a_vt_volt_um 0 or \"preset\", not " +
                            fmt(r.a_vt_volt_um));
  if (r.leakage) c.fail("sweep.adc", why + "has no leakage model (\"leakage\": [false])");
}

}  // namespace

const char* to_string(MapFamily f) {
  switch (f) {
    case MapFamily::Empty: return "empty";
    case MapFamily::Random: return "random";
    case MapFamily::Street: return "street";
    case MapFamily::Maze: return "maze";
  }
  return "?";
}

const char* to_string(AdcPath a) { return a == AdcPath::Cosim ? "cosim" : "ideal"; }

const char* to_string(GoalPlacement g) {
  switch (g) {
    case GoalPlacement::Center: return "center";
    case GoalPlacement::Corner: return "corner";
    case GoalPlacement::None: return "none";
  }
  return "?";
}

std::string MapSpec::label() const {
  switch (family) {
    case MapFamily::Empty: return "empty";
    case MapFamily::Random: {
      char buf[64];
      std::snprintf(buf, sizeof buf, "random(%g,seed=%llu)", density, static_cast<unsigned long long>(seed));
      return buf;
    }
    case MapFamily::Maze: return "maze(w=" + std::to_string(corridor_width) + (closed ? ",closed)" : ")");
    case MapFamily::Street: return "street(" + file_label + ")";
  }
  return "?";
}

std::uint64_t fnv1a64(const std::string& bytes) {
  // FNV-1a, 64-bit: offset basis 14695981039346656037, prime 1099511628211.
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char ch : bytes) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hash_hex(const std::string& text) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return buf;
}

std::string canonical_text(const RunSpec& r, const SweepSettings& s, bool with_n) {
  std::string t;
  if (with_n) t += "n=" + std::to_string(r.n) + ";";
  t += "bc=" + std::string(to_string(r.boundary));
  if (r.boundary == BoundaryMix::Mixed) t += ";k=" + fmt(r.k);
  t += ";map=" + std::string(to_string(r.map.family));
  switch (r.map.family) {
    case MapFamily::Empty: break;
    case MapFamily::Random:
      t += ";density=" + fmt(r.map.density) + ";map_seed=" + std::to_string(r.map.seed);
      break;
    case MapFamily::Maze:
      t += ";corridor=" + std::to_string(r.map.corridor_width) + (r.map.closed ? ";closed=1" : "");
      break;
    case MapFamily::Street:
      t += ";file=" + r.map.file_label + ";file_fnv=" + std::to_string(r.map.file_hash);
      break;
  }
  t += ";goal=" + std::string(to_string(r.goal));
  t += ";process=" + r.process + ";model=" + emulator::to_string(r.model);
  t += ";v_gate=" + fmt(r.v_gate_volt) + ";c_node=" + fmt(r.c_node_farad);
  t += ";bits=" + std::to_string(r.adc_bits);
  // Ideal runs keep the key they had before the adc key existed (their CSVs resume).
  if (r.adc == AdcPath::Cosim) t += ";adc=cosim";
  t += ";a_vt=" + fmt(r.a_vt_volt_um);
  if (r.a_vt_volt_um > 0.0) t += ";mismatch_seed=" + std::to_string(r.mismatch_seed);
  t += ";leakage=" + std::string(r.leakage ? "1" : "0");
  t += ";t_max=" + fmt(s.t_max_s) +
       ";noise=" + (s.kt_c_noise ? std::to_string(s.noise_seed) : std::string("off"));
  t += ";ideal_clamps=" + std::string(s.ideal_clamps ? "1" : "0");
  // The linear solver changes the trajectory only within the integrator's tolerances, but a
  // resumed CSV must be the same computation: it is part of the key.
  t += ";solver=" + std::to_string(static_cast<int>(s.solver));
  return t;
}

std::string run_key(const RunSpec& run, const SweepSettings& settings) {
  return hash_hex(canonical_text(run, settings, true));
}
std::string group_key(const RunSpec& run, const SweepSettings& settings) {
  return hash_hex(canonical_text(run, settings, false));
}

emulator::EmulatorParams emulator_params(const RunSpec& run, const SweepSettings& settings) {
  emulator::EmulatorParams p;
  p.process = emulator::process_preset(run.process);
  p.process.c_node_farad = run.c_node_farad;
  p.process.a_vt_volt_um = run.a_vt_volt_um > 0.0 ? run.a_vt_volt_um : p.process.a_vt_volt_um;
  if (run.a_vt_volt_um > 0.0) p.mismatch_seed = run.mismatch_seed;
  p.model = run.model;
  p.leakage = run.leakage;
  p.ideal_clamps = settings.ideal_clamps;
  p.linear_solver = settings.solver;
  p.init_volt = 0.0;
  // CVODE's tolerances at the level a settle run to the finest ADC (kMaxAdcBits) ties them to
  // (Emulator::run_until_settled: rtol V_high <= e / 100, atol <= e / 1000, e = tol or tol / 4
  // for MOSFET), for every run: so they do not depend on adc_bits, and the runs of a group
  // settled on one array stay equal to separate runs (docs/sweeps.md).
  const double e_rel =
      std::ldexp(1.0, -(kMaxAdcBits + 1)) * (run.model == emulator::ChannelModel::Mosfet ? 0.25 : 1.0);
  p.rtol = std::min(p.rtol, 0.01 * e_rel);
  p.atol_volt = std::min(p.atol_volt, 1e-3 * e_rel * p.process.v_high_volt);
  return p;
}

Grid scale_map(const Grid& src, Index n) {
  const Index w = src.shape().extent(0), h = src.shape().extent(1);
  Grid out(GridShape({n, n}));
  // In units of 1/n source cells, target column x covers [x w, (x+1) w) and source column sx
  // covers [sx n, (sx+1) n): every overlap is an integer, the majority test exact.
  for (Index y = 0; y < n; ++y) {
    const Index y0 = y * h, y1 = (y + 1) * h;
    for (Index x = 0; x < n; ++x) {
      const Index x0 = x * w, x1 = (x + 1) * w;
      Index blocked = 0;
      for (Index sy = y0 / n; sy * n < y1; ++sy) {
        const Index oy = std::min(y1, (sy + 1) * n) - std::max(y0, sy * n);
        for (Index sx = x0 / n; sx * n < x1; ++sx) {
          const Index ox = std::min(x1, (sx + 1) * n) - std::max(x0, sx * n);
          if (src[sx + w * sy] != CellKind::Free) blocked += ox * oy;
        }
      }
      // blocked area >= half of the box's area w h (in the same units)
      if (2 * blocked >= w * h) out[x + n * y] = CellKind::DirichletObstacle;
    }
  }
  return out;
}

Grid build_map(const MapSpec& map, Index n) {
  switch (map.family) {
    case MapFamily::Empty: return generate_empty({n, n});
    case MapFamily::Random: return generate_random({n, n}, map.density, map.seed);
    case MapFamily::Maze: {
      if (!map.closed) return generate_maze({n, n}, map.corridor_width, 0, MazeStyle::Serpentine);
      // The maze of side n - 2 inside a wall frame, a Source in the last room of the serpentine
      // (map_generator.h: rooms at pitch w + 1, boustrophedon rows; the last row runs left to
      // right when the room count per axis is odd).
      const Index inner = n - 2, w = map.corridor_width, rooms = (inner + 1) / (w + 1);
      const Grid m = generate_maze({inner, inner}, w, 0, MazeStyle::Serpentine);
      Grid g(GridShape({n, n}), CellKind::DirichletObstacle);
      for (Index y = 0; y < inner; ++y)
        for (Index x = 0; x < inner; ++x) g[(x + 1) + n * (y + 1)] = m[x + inner * y];
      const Index rx = rooms % 2 == 1 ? rooms - 1 : 0, ry = rooms - 1;
      const Index sx = 1 + rx * (w + 1) + (rooms % 2 == 1 ? w - 1 : 0), sy = 1 + ry * (w + 1) + w - 1;
      g[sx + n * sy] = CellKind::Source;
      return g;
    }
    case MapFamily::Street: {
      if (!map.source) throw InputError("street map " + map.file + ": not loaded");
      return scale_map(*map.source, n);
    }
  }
  throw InputError("unknown map family");
}

Index choose_goal(const Grid& map, GoalPlacement placement) {
  if (placement == GoalPlacement::None) return -1;
  const Index w = map.shape().extent(0), h = map.shape().extent(1), size = map.size();
  // Label the 4-connected free components; the goal goes into the largest (first found on ties),
  // so that the reachable set is the bulk of the map, not a courtyard.
  std::vector<Index> comp(static_cast<std::size_t>(size), -1);
  std::vector<Index> stack;
  Index best_comp = -1, best_size = 0, ncomp = 0;
  for (Index s = 0; s < size; ++s) {
    if (map[s] != CellKind::Free || comp[static_cast<std::size_t>(s)] >= 0) continue;
    Index count = 0;
    comp[static_cast<std::size_t>(s)] = ncomp;
    stack.assign(1, s);
    while (!stack.empty()) {
      const Index c = stack.back();
      stack.pop_back();
      ++count;
      for (int axis = 0; axis < 2; ++axis)
        for (int dir : {-1, 1}) {
          const Index nb = map.shape().neighbor(c, axis, dir);
          if (nb >= 0 && map[nb] == CellKind::Free && comp[static_cast<std::size_t>(nb)] < 0) {
            comp[static_cast<std::size_t>(nb)] = ncomp;
            stack.push_back(nb);
          }
        }
    }
    if (count > best_size) best_size = count, best_comp = ncomp;
    ++ncomp;
  }
  if (best_comp < 0) throw InputError("the map has no free cell for the goal");
  Index best = -1;
  double best_d = 0.0;
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x) {
      const Index c = x + w * y;
      if (comp[static_cast<std::size_t>(c)] != best_comp) continue;
      const double dx = placement == GoalPlacement::Center
                            ? 2.0 * static_cast<double>(x) - static_cast<double>(w - 1)
                            : static_cast<double>(x);
      const double dy = placement == GoalPlacement::Center
                            ? 2.0 * static_cast<double>(y) - static_cast<double>(h - 1)
                            : static_cast<double>(y);
      const double d = dx * dx + dy * dy;
      if (best < 0 || d < best_d) best = c, best_d = d;
    }
  return best;
}

SweepConfig parse_sweep_config(const std::string& text, const std::string& path,
                               const std::string& base_dir) {
  const Ctx c(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset: turn it into a line for the message.
    long line = 1;
    for (std::size_t i = 0; i < std::min<std::size_t>(e.byte, text.size()); ++i)
      if (text[i] == '\n') ++line;
    throw InputError(where(path, line, std::string("not valid JSON: ") + e.what()));
  }
  if (!root.is_object()) c.fail("(top level)", "expected a JSON object, got " + type_name(root));
  check_keys(c, root, "", {"description", "sweep", "settings", "plots"});
  SweepConfig cfg;
  cfg.path = path;
  if (root.contains("description")) cfg.description = get_string(c, root["description"], "description");

  SweepSettings& st = cfg.settings;
  if (root.contains("settings")) {
    const json& s = root["settings"];
    if (!s.is_object()) c.fail("settings", "expected an object, got " + type_name(s));
    check_keys(c, s, "settings", {"t_max_s", "kt_c_noise", "noise_seed", "ideal_clamps", "solver"});
    if (s.contains("t_max_s")) {
      st.t_max_s = get_number(c, s["t_max_s"], "settings.t_max_s");
      if (!(st.t_max_s > 0.0)) c.fail("settings.t_max_s", "must be a time > 0 s");
    }
    if (s.contains("kt_c_noise")) st.kt_c_noise = get_bool(c, s["kt_c_noise"], "settings.kt_c_noise");
    if (s.contains("noise_seed")) st.noise_seed = get_seed(c, s["noise_seed"], "settings.noise_seed");
    if (s.contains("ideal_clamps")) st.ideal_clamps = get_bool(c, s["ideal_clamps"], "settings.ideal_clamps");
    if (s.contains("solver")) {
      const std::string v = get_string(c, s["solver"], "settings.solver");
      using LS = emulator::EmulatorParams::LinearSolver;
      if (v == "auto")
        st.solver = LS::Auto;
      else if (v == "klu")
        st.solver = LS::Klu;
      else if (v == "krylov")
        st.solver = LS::Krylov;
      else
        c.fail("settings.solver", "unknown solver \"" + v + "\" (expected auto, klu or krylov)");
    }
  }

  if (!root.contains("sweep")) c.fail("sweep", "missing: the parameter grid (at least {\"n\": [...]})");
  const json& sw = root["sweep"];
  if (!sw.is_object()) c.fail("sweep", "expected an object, got " + type_name(sw));
  check_keys(c, sw, "sweep",
             {"n", "boundary", "map", "goal", "process", "model", "v_gate_volt", "c_node_farad", "adc_bits",
              "a_vt_volt_um", "mismatch_seed", "leakage", "adc"});
  if (!sw.contains("n")) c.fail("sweep.n", "missing: the array sizes N (N x N cells), e.g. [16, 32, 64]");

  const auto ns = parse_list<Index>(c, sw, "n", {}, [&](const json& v, const std::string& p) {
    return static_cast<Index>(get_int(c, v, p, 3, kMaxN));
  });
  std::vector<BoundaryChoice> bcs = {{BoundaryMix::Dirichlet, 1.0}};
  if (sw.contains("boundary"))
    bcs = parse_boundaries(c, require_list(c, sw["boundary"], "sweep.boundary"), "sweep.boundary");
  std::map<std::string, std::shared_ptr<const Grid>> street_cache;
  std::vector<MapSpec> maps = {MapSpec{}};
  if (sw.contains("map"))
    maps = parse_maps(c, require_list(c, sw["map"], "sweep.map"), "sweep.map", base_dir, street_cache);
  const auto goals = parse_list<GoalPlacement>(
      c, sw, "goal", {GoalPlacement::Center}, [&](const json& v, const std::string& p) {
        const std::string s = get_string(c, v, p);
        if (s == "center") return GoalPlacement::Center;
        if (s == "corner") return GoalPlacement::Corner;
        if (s == "none") return GoalPlacement::None;
        c.fail(p, "unknown goal placement \"" + s + "\" (expected center, corner or none)");
      });
  const auto procs =
      parse_list<std::string>(c, sw, "process", {"2um"}, [&](const json& v, const std::string& p) {
        const std::string s = get_string(c, v, p);
        try {
          emulator::process_preset(s, p);
        } catch (const InputError& e) {
          c.fail(p, e.what());
        }
        return s;
      });
  const auto models = parse_list<ChannelModel>(
      c, sw, "model", {ChannelModel::Linear}, [&](const json& v, const std::string& p) {
        const std::string s = get_string(c, v, p);
        if (s == "linear") return ChannelModel::Linear;
        if (s == "mosfet") return ChannelModel::Mosfet;
        c.fail(p, "unknown model \"" + s + "\" (expected linear or mosfet)");
      });
  using OptD = std::optional<double>;
  const auto v_gates =
      parse_list<OptD>(c, sw, "v_gate_volt", {std::nullopt}, [&](const json& v, const std::string& p) {
        const OptD x = get_number_or_preset(c, v, p);
        if (x && !(*x > 0.0)) c.fail(p, "a gate voltage must be > 0 V");
        return x;
      });
  const auto c_nodes =
      parse_list<OptD>(c, sw, "c_node_farad", {std::nullopt}, [&](const json& v, const std::string& p) {
        const OptD x = get_number_or_preset(c, v, p);
        if (x && !(*x > 0.0)) c.fail(p, "a node capacitance must be > 0 F");
        return x;
      });
  const auto bits = parse_list<int>(c, sw, "adc_bits", {10}, [&](const json& v, const std::string& p) {
    return static_cast<int>(get_int(c, v, p, 6, kMaxAdcBits));
  });
  const auto a_vts = parse_list<OptD>(c, sw, "a_vt_volt_um", {0.0}, [&](const json& v, const std::string& p) {
    const OptD x = get_number_or_preset(c, v, p);
    if (x && *x < 0.0) c.fail(p, "A_VT must be >= 0 V um (0: no mismatch)");
    return x;
  });
  const auto mseeds = parse_list<std::uint64_t>(
      c, sw, "mismatch_seed", {1}, [&](const json& v, const std::string& p) { return get_seed(c, v, p); });
  const auto leaks = parse_list<bool>(c, sw, "leakage", {false},
                                      [&](const json& v, const std::string& p) { return get_bool(c, v, p); });
  const auto adcs =
      parse_list<AdcPath>(c, sw, "adc", {AdcPath::Ideal}, [&](const json& v, const std::string& p) {
        const std::string s = get_string(c, v, p);
        if (s == "ideal") return AdcPath::Ideal;
        if (s == "cosim") return AdcPath::Cosim;
        c.fail(p, "unknown ADC path \"" + s + "\" (expected ideal or cosim)");
      });

  // The size of the product before expanding it (guards against a huge typo).
  const double count = static_cast<double>(ns.size()) * static_cast<double>(bcs.size()) *
                       static_cast<double>(maps.size()) * static_cast<double>(goals.size()) *
                       static_cast<double>(procs.size()) * static_cast<double>(models.size()) *
                       static_cast<double>(v_gates.size()) * static_cast<double>(c_nodes.size()) *
                       static_cast<double>(bits.size()) * static_cast<double>(a_vts.size()) *
                       static_cast<double>(mseeds.size()) * static_cast<double>(leaks.size()) *
                       static_cast<double>(adcs.size());
  if (count > static_cast<double>(kMaxRuns))
    c.fail("sweep", "the parameter grid has " + fmt(count) + " runs, more than the limit of " +
                        std::to_string(kMaxRuns));

  // Maps: every (map, n) must be buildable and hold a goal cell.
  for (std::size_t mi = 0; mi < maps.size(); ++mi) {
    for (Index n : ns) {
      const MapSpec& m = maps[mi];
      if (m.family == MapFamily::Maze && (n + 1 - (m.closed ? 2 : 0)) / (m.corridor_width + 1) < 2)
        c.fail("sweep.map[" + std::to_string(mi) + "]",
               "maze corridor_width " + std::to_string(m.corridor_width) +
                   " is too wide for n = " + std::to_string(n) +
                   " (a serpentine maze needs (n + 1) / (corridor_width + 1) >= 2 corridors)");
      for (GoalPlacement g : goals) {
        if (g == GoalPlacement::None) continue;
        try {
          choose_goal(build_map(m, n), g);
        } catch (const InputError& e) {
          c.fail("sweep.map[" + std::to_string(mi) + "]",
                 m.label() + " at n = " + std::to_string(n) + ": " + e.what());
        }
      }
    }
  }

  std::set<std::string> seen;
  for (Index n : ns)
    for (const auto& bc : bcs)
      for (const auto& m : maps)
        for (GoalPlacement g : goals)
          for (const auto& proc : procs)
            for (ChannelModel model : models)
              for (const OptD& vg : v_gates)
                for (const OptD& cn : c_nodes)
                  for (int b : bits)
                    for (const OptD& avt : a_vts)
                      for (std::uint64_t ms : mseeds)
                        for (bool leak : leaks)
                          for (AdcPath adc : adcs) {
                            const emulator::ProcessParams pp = emulator::process_preset(proc);
                            RunSpec r;
                            r.n = n;
                            r.boundary = bc.mix;
                            r.k = bc.k;
                            r.map = m;
                            r.goal = g;
                            r.process = proc;
                            r.model = model;
                            r.v_gate_volt = vg ? *vg : pp.v_gate_volt;
                            r.c_node_farad = cn ? *cn : pp.c_node_farad;
                            r.adc_bits = b;
                            r.a_vt_volt_um = avt ? *avt : pp.a_vt_volt_um;
                            r.mismatch_seed = r.a_vt_volt_um > 0.0 ? ms : 0;
                            r.leakage = leak;
                            r.adc = adc;
                            if (!seen.insert(canonical_text(r, st)).second) continue;  // a duplicate point
                            emulator::EmulatorParams ep = emulator_params(r, st);
                            ep.process.v_gate_volt = r.v_gate_volt;  // validate the run's gate voltage too
                            try {
                              emulator::validate(ep);
                            } catch (const InputError& e) {
                              c.fail("sweep", "process " + proc + " with v_gate_volt " + fmt(r.v_gate_volt) +
                                                  ", c_node_farad " + fmt(r.c_node_farad) + ": " + e.what());
                            }
                            if (adc == AdcPath::Cosim) check_cosim_run(c, r, pp);
                            cfg.runs.push_back(std::move(r));
                          }
  cfg.plots = root.contains("plots") ? parse_plots(c, root["plots"]) : default_plot_specs();
  check_plot_selections(c, cfg);
  return cfg;
}

SweepConfig load_sweep_config(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(where(path, 0, "no such config file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where(path, 0, "cannot read the config file"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::path base = std::filesystem::path(path).parent_path();
  if (base.empty()) base = ".";
  return parse_sweep_config(ss.str(), path, base.string());
}

}  // namespace hfgrid::sweep
