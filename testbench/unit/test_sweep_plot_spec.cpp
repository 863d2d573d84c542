// The `"plots"` section of a sweep config: every kind of bad spec names the file and the key
// before anything runs; the `where` filter selects exactly the rows counted by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include "expect_error.h"
#include "hfgrid/core/error.h"
#include "hfgrid/sweep/plot_spec.h"
#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_plots.h"
#include "hfgrid/sweep/sweep_run.h"
#include "private_temp.h"

namespace hfgrid::sweep {
namespace {

// 2 sizes x 2 boundaries x 2 bit widths x (A_VT 0 or 3 mV um) = 16 runs.
const std::string kGrid = R"("sweep": {"n": [8, 16], "boundary": ["dirichlet", "neumann"],
                                       "adc_bits": [8, 10], "a_vt_volt_um": [0, 0.003]})";

SweepConfig parse_plots(const std::string& plots) {
  return parse_sweep_config("{" + kGrid + ", \"plots\": " + plots + "}", "cfg.json", ".");
}

void expect_error(const std::string& plots, const std::vector<std::string>& fragments) {
  SCOPED_TRACE(plots);
  test::expect_input_error([&] { parse_plots(plots); }, fragments,
                           "cfg.json: ");  // names the config file first
}

/// The CSV table of the config's runs with an empty result (status ok): the parameter columns
/// are those a finished sweep writes.
CsvTable table_of(const SweepConfig& cfg) {
  CsvTable t;
  t.header = csv_columns();
  t.path = "results.csv";
  for (const auto& r : cfg.runs) t.rows.push_back(csv_row(r, cfg.settings, RunResult{}));
  return t;
}

TEST(SweepPlotSpec, BadSpecsNameTheConfigAndKey) {
  expect_error(R"({"kind": "settling_vs_n", "file": "a.png"})", {"plots", "expected a list"});
  expect_error(R"([])", {"plots", "empty list"});
  expect_error(R"([{"file": "a.png"}])", {"plots[0]", "missing key \"kind\"", "settling_vs_n"});
  expect_error(R"([{"kind": "settling_vs_bits", "file": "a.png"}])",
               {"plots[0].kind", "unknown plot kind \"settling_vs_bits\"", "min_diff_vs_n"});
  expect_error(R"([{"kind": "settling_vs_n"}])", {"plots[0]", "missing key \"file\""});
  expect_error(R"([{"kind": "settling_vs_n", "file": "../a.png"}])", {"plots[0].file", "plain PNG"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.svg"}])", {"plots[0].file", "plain PNG"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png"}, {"kind": "min_diff_vs_n", "file": "a.png"}])",
               {"plots[1].file", "earlier plot"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png", "colour": "red"}])",
               {"plots[0].colour", "unknown key"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png", "where": {"bits": 10}}])",
               {"plots[0].where.bits", "unknown column 'bits'", "adc_bits"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png", "where": {"validity_percent": 100}}])",
               {"plots[0].where.validity_percent", "result column"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png", "series": ["process", "colour"]}])",
               {"plots[0].series[1]", "unknown column 'colour'"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png", "where": {"n": []}}])",
               {"plots[0].where.n", "empty list"});
  expect_error(R"([{"kind": "settling_vs_n", "file": "a.png", "where": {"n": [{"min": 8}]}}])",
               {"plots[0].where.n[0]", "expected a number, a string or a boolean"});
  // Empty selections, found against the expanded runs before anything runs.
  expect_error(R"([{"kind": "validity_vs_bits", "file": "a.png", "where": {"adc_bits": 12}}])",
               {"plots[0].where.adc_bits", "12 matches no run", "values here: 10, 8"});
  expect_error(R"([{"kind": "validity_vs_bits", "file": "a.png", "where": {"n": [8, 32]}}])",
               {"plots[0].where.n[1]", "32 matches no run"});
  expect_error(R"([{"kind": "validity_vs_bits", "file": "a.png", "where": {"process": "65nm"}}])",
               {"plots[0].where.process", "\"65nm\" matches no run"});
  expect_error(R"([{"kind": "validity_vs_bits", "file": "a.png", "where": {"k": 0.5}}])",
               {"plots[0].where.k", "matches no run", "(empty)"});
  // a_vt 0 runs have no mismatch seed (empty): each clause matches runs, not both together.
  expect_error(
      R"([{"kind": "validity_vs_bits", "file": "a.png", "where": {"a_vt_volt_um": 0, "mismatch_seed": 1}}])",
      {"plots[0].where", "selects no run"});
}

TEST(SweepPlotSpec, DefaultsWithoutAPlotsSection) {
  const SweepConfig cfg = parse_sweep_config("{" + kGrid + "}", "cfg.json", ".");
  ASSERT_EQ(cfg.plots.size(), 4u);
  EXPECT_EQ(cfg.plots[0].file, "sweep_settling.png");
  EXPECT_EQ(cfg.plots[3].file, "sweep_min_drop.png");
  for (const auto& p : cfg.plots) EXPECT_TRUE(p.where.empty());
}

TEST(SweepPlotSpec, WhereSelectsExactlyTheHandCountedRows) {
  const SweepConfig cfg = parse_plots(R"([
    {"kind": "settling_vs_n", "file": "all.png"},
    {"kind": "validity_vs_bits", "file": "one.png", "where": {"n": 16, "boundary": "neumann", "a_vt_volt_um": 0.003}},
    {"kind": "min_diff_vs_n", "file": "two.png", "where": {"adc_bits": [10], "a_vt_volt_um": [0, 0.003], "leakage": false},
     "series": ["boundary"], "title": "t"},
    {"kind": "validity_vs_mismatch", "file": "three.png", "where": {"map": "empty", "n": [8, 16.0], "mismatch_seed": 1}}])");
  ASSERT_EQ(cfg.runs.size(), 16u);
  ASSERT_EQ(cfg.plots.size(), 4u);
  EXPECT_EQ(cfg.plots[2].series, std::vector<std::string>{"boundary"});
  EXPECT_EQ(cfg.plots[2].title, "t");
  EXPECT_EQ(cfg.plots[2].stem(), "two");
  const CsvTable t = table_of(cfg);
  using Key = std::tuple<std::string, std::string, std::string, std::string>;  // n, boundary, bits, A_VT
  auto keys = [&](const CsvTable& s) {
    std::set<Key> out;
    for (const auto& r : s.rows)
      out.insert(
          {r[s.column("n")], r[s.column("boundary")], r[s.column("adc_bits")], r[s.column("a_vt_volt_um")]});
    EXPECT_EQ(out.size(), s.rows.size());  // no row twice
    return out;
  };
  EXPECT_EQ(select_rows(t, cfg.plots[0]).rows.size(), 16u);
  // By hand: N = 16, Neumann, A_VT = 3 mV um leaves the two bit widths.
  EXPECT_EQ(keys(select_rows(t, cfg.plots[1])),
            (std::set<Key>{{"16", "neumann", "8", "0.003"}, {"16", "neumann", "10", "0.003"}}));
  // 10 bits, either A_VT, no leakage (every run): 2 sizes x 2 boundaries x 2 A_VT.
  std::set<Key> ten;
  for (const char* n : {"8", "16"})
    for (const char* b : {"dirichlet", "neumann"})
      for (const char* a : {"0", "0.003"}) ten.insert({n, b, "10", a});
  EXPECT_EQ(keys(select_rows(t, cfg.plots[2])), ten);
  // mismatch_seed 1 exists only with A_VT > 0 (empty otherwise): the 8 runs with A_VT = 3 mV um;
  // 16.0 matches the CSV's "16".
  std::set<Key> seeded;
  for (const char* n : {"8", "16"})
    for (const char* b : {"dirichlet", "neumann"})
      for (const char* bits : {"8", "10"}) seeded.insert({n, b, bits, "0.003"});
  EXPECT_EQ(keys(select_rows(t, cfg.plots[3])), seeded);
}

TEST(SweepPlotSpec, WhereValuesCompareNumbersNumericallyAndTextExactly) {
  WhereValue num;
  num.numeric = true;
  num.number = 0.03;
  EXPECT_TRUE(num.matches("0.03"));
  EXPECT_TRUE(num.matches("0.0300000000"));
  EXPECT_TRUE(num.matches("3e-2"));
  EXPECT_FALSE(num.matches("0.0301"));
  EXPECT_FALSE(num.matches(""));
  EXPECT_FALSE(num.matches("0.03x"));
  WhereValue zero;
  zero.numeric = true;
  EXPECT_TRUE(zero.matches("0"));
  EXPECT_FALSE(zero.matches("1e-300"));
  WhereValue text;
  text.text = "street(Berlin_1_256.map)";
  EXPECT_TRUE(text.matches("street(Berlin_1_256.map)"));
  EXPECT_FALSE(text.matches("street(Berlin_1_256.MAP)"));
}

TEST(SweepPlotSpec, EmptySelectionInTheCsvIsAnErrorBeforeAnyFileIsWritten) {
  const SweepConfig cfg = parse_plots(R"([
    {"kind": "settling_vs_n", "file": "ok.png"},
    {"kind": "validity_vs_bits", "file": "bits.png", "where": {"n": 16}}])");
  CsvTable t = table_of(cfg);
  // A partial CSV: only the N = 8 rows are done.
  std::erase_if(t.rows, [&](const auto& r) { return r[t.column("n")] == "16"; });
  const test::PrivateTempDir tmp("hfgrid_plot_spec");
  const auto dir = tmp.path() / "plots";
  test::expect_input_error([&] { write_plots(t, dir.string(), cfg.plots, "cfg.json", false); }, {},
                           "cfg.json: plots[1].where: selects none of the 8 rows of results.csv");
  EXPECT_FALSE(std::filesystem::exists(dir / "ok.gp"));
  // A folder that cannot be made (under a regular file): bad input naming --plots, no exception
  // of std::filesystem escaping.
  std::ofstream(tmp.path() / "file") << "x";
  test::expect_input_error(
      [&] {
        write_plots(table_of(cfg), (tmp.path() / "file" / "plots").string(), cfg.plots, "cfg.json", false);
      },
      {"--plots: cannot create the folder", "Not a directory"});
  // With every row the scripts are written under the specs' names (gnuplot not run).
  const auto pngs = write_plots(table_of(cfg), dir.string(), cfg.plots, "cfg.json", false);
  ASSERT_EQ(pngs.size(), 2u);
  EXPECT_EQ(pngs[1], (dir / "bits.png").string());
  EXPECT_TRUE(std::filesystem::exists(dir / "bits.gp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ok.dat"));
  std::filesystem::remove_all(dir);
}

TEST(SweepPlotSpec, PlotTextMustBePrintableUtf8OnOneLine) {
  // A newline would end gnuplot's string and start a command (`system "..."` runs a shell).
  const auto title = [](const std::string& t) {
    return "[{\"kind\": \"settling_vs_n\", \"file\": \"a.png\", \"title\": \"" + t + "\"}]";
  };
  expect_error(title("x\\nsystem \\\"touch X\\\""), {"plots[0].title: ", "control character U+000A"});
  expect_error(title("a\\tb"), {"plots[0].title", "U+0009"});
  expect_error(title("a\\u007fb"), {"plots[0].title", "U+007F"});
  expect_error(title("a\\u0085b"), {"plots[0].title", "U+0085"});  // C1 (NEL), valid UTF-8
  expect_error(title("a\\u2028b"), {"plots[0].title", "line break U+2028"});
  // Ill-formed UTF-8 is refused by the JSON parser, with the key it was reading.
  for (const std::string bad : {"a\xff", "a\xc0\xaf" /* overlong '/' */, "a\xed\xa0\x80" /* a surrogate */,
                                "a\xe2\x82" /* cut short */}) {
    SCOPED_TRACE(bad);
    test::expect_input_error([&] { parse_plots(title(bad)); },
                             {"plots[0].title: not valid JSON", "ill-formed UTF-8"}, "cfg.json:");
  }
  // Printable text of any script is fine, quotes and backslashes included (escaped where written).
  const SweepConfig ok = parse_plots(title("Einschwingzeit \xe2\x80\x93 \xc2\xb5s, \\\"q\\\" 'a' \\\\ `x`"));
  EXPECT_EQ(ok.plots[0].title, "Einschwingzeit \xe2\x80\x93 \xc2\xb5s, \"q\" 'a' \\ `x`");
}

/// The lines of a file.
std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(SweepPlots, TextCannotEndAScriptStringOrADataLine) {
  // The config's text is printable (checked at load); the CSV's may be anything, e.g. a process
  // name with a newline in a file someone edited.
  const SweepConfig cfg = parse_plots(R"([{"kind": "validity_vs_bits", "file": "v.png",
      "title": "it's \"q\" C:\\dir\\ `touch NO` @x", "series": ["process"]}])");
  CsvTable t = table_of(cfg);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    auto& r = t.rows[i];
    r[t.column("validity_percent")] = "100";
    if (i % 2) r[t.column("process")] = "evil\nsystem \"touch NO\"\r\n`touch NO` \\";
  }
  const test::PrivateTempDir tmp("hfgrid_plot_text");
  const auto dir = tmp.path() / "plots";
  write_plots(t, dir.string(), cfg.plots, "cfg.json", false);
  const auto gp = lines_of(dir / "v.gp");
  std::string script;
  for (const auto& l : gp) {
    script += l + "\n";
    EXPECT_EQ(l.rfind("system", 0), std::string::npos) << l;
  }
  // With a single quote: double-quoted, backslash, double quote and backquote escaped (gnuplot
  // runs `command` in double quotes).
  EXPECT_NE(std::find(gp.begin(), gp.end(), R"(set title "it's \"q\" C:\\dir\\ \`touch NO\` @x")"), gp.end())
      << script;
  // Without one: single-quoted, where nothing is special; the line breaks are gone.
  EXPECT_NE(script.find(R"(title 'evil?system "touch NO"??`touch NO` \')"), std::string::npos) << script;
  const auto dat = lines_of(dir / "v.dat");
  EXPECT_NE(std::find(dat.begin(), dat.end(), R"(# evil?system "touch NO"??`touch NO` \)"), dat.end());
  for (const auto& l : dat)
    EXPECT_TRUE(l.empty() || l[0] == '#' || std::isdigit(static_cast<unsigned char>(l[0]))) << l;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hfgrid::sweep
