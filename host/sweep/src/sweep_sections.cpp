// The list-valued sections of a sweep config (sweep_sections.h).
#include "sweep_sections.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "hfgrid/core/error.h"
#include "hfgrid/core/hash.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {

namespace {

std::string read_file_bytes(const std::string& path) {
  return read_input_file(path, default_input_limits().max_raster_file_bytes());
}

}  // namespace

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
        // The file's name is the map's label, which the plots print (series keys, data files).
        const std::string given = get_text(c, fs[a], pf);
        std::filesystem::path fp(given);
        if (fp.is_relative()) fp = std::filesystem::path(base_dir) / fp;
        const std::string resolved = fp.lexically_normal().string();
        // The error_code overload: a name the file system refuses (too long, a component that is
        // not a folder, no permission) is the config's mistake, not an exception to escape.
        std::error_code fs_err;
        const std::filesystem::file_type type = std::filesystem::status(resolved, fs_err).type();
        if (type == std::filesystem::file_type::not_found) c.fail(pf, "no such map file: " + resolved);
        if (fs_err) c.fail(pf, "cannot look up the map file " + resolved + ": " + fs_err.message());
        if (type != std::filesystem::file_type::regular) c.fail(pf, "no such map file: " + resolved);
        MapSpec m;
        m.family = MapFamily::Street;
        m.file = resolved;
        m.file_label = fp.filename().string();
        try {
          m.file_hash = fnv1a64(read_file_bytes(resolved));
        } catch (const InputError& e) {
          c.fail(pf, e.what());
        }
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
    if (v.contains("title")) s.title = get_text(c, v["title"], p + ".title");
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

}  // namespace hfgrid::sweep
