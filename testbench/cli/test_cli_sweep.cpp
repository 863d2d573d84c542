// hfgrid sweep end to end: bad configs exit 2 before anything runs; a sweep killed with SIGKILL
// midway (and a row cut mid-write) and restarted gives the CSV of an uninterrupted run, row
// order and the timing column aside; plots are written.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "hfgrid/emulator/emulator.h"
#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::test {
namespace {

std::string write_config(const std::string& name, const std::string& text) {
  const auto p = temp_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::size_t count_lines(const std::filesystem::path& p) {
  const std::string s = slurp(p);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

/// The rows without the header and the wall_s column, sorted: what must agree across runs.
std::vector<std::string> comparable_rows(const std::filesystem::path& p) {
  std::istringstream in(slurp(p));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "wall_s");
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));  // wall_s is last
  std::sort(rows.begin(), rows.end());
  return rows;
}

/// Starts `hfgrid ARGS...` without waiting (stdout and stderr to /dev/null).
pid_t start_cli(const std::vector<std::string>& args) {
  std::vector<char*> argv = {const_cast<char*>(HFGRID_BIN)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(HFGRID_BIN, argv.data());
    ::_exit(127);
  }
  return pid;
}

TEST(CliSweep, OutThatIsNotACsvOfThisSweepIsLeftAsItIs) {
  // A config without a final newline: the old resume cut its only line and wrote the CSV over it.
  const std::string text = R"({"sweep": {"n": [8]}})";
  const auto cfg = write_config("self.json", text);
  const auto sub = temp_dir() / "sub";
  std::filesystem::create_directories(sub);
  std::filesystem::remove(temp_dir() / "self-link.json");
  std::filesystem::create_symlink(cfg, temp_dir() / "self-link.json");
  for (const std::string& out :
       {cfg, (sub / ".." / "self.json").string(), (temp_dir() / "self-link.json").string()}) {
    SCOPED_TRACE(out);
    const CliResult r = run_cli("sweep " + cfg + " --out " + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(out + ": --out is the config file"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(cfg), text);
  }
  // A file without a final newline and another header: refused before its last line is cut.
  const auto x = temp_dir() / "x.csv";
  std::ofstream(x, std::ios::binary | std::ios::trunc) << "a\nb";
  const CliResult r = run_cli("sweep " + cfg + " --out " + x.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(x.string() + ":1: not a sweep CSV"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("left as it is"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(x), "a\nb");
  // A FIFO or a device as --out: refused without blocking on it or writing to it.
  const auto fifo = temp_dir() / "out.fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliResult f = run_cli("sweep " + cfg + " --out " + fifo.string());
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_NE(f.err.find(fifo.string() + ": is not a regular file"), std::string::npos) << f.err;
  const CliResult d = run_cli("sweep " + cfg + " --out /dev/null");
  EXPECT_EQ(d.code, 2) << d.err;
  EXPECT_NE(d.err.find("/dev/null: is not a regular file"), std::string::npos) << d.err;
  // A folder for --out that cannot be made (under a regular file): exit 2 naming the option.
  const CliResult n = run_cli("sweep " + cfg + " --out " + (x / "sub" / "o.csv").string());
  EXPECT_EQ(n.code, 2) << n.err;
  EXPECT_NE(n.err.find("--out: cannot create the folder " + (x / "sub").string()), std::string::npos)
      << n.err;
  EXPECT_EQ(slurp(x), "a\nb");
}

TEST(CliSweep, PlotTextCannotRunGnuplotCommands) {
  const auto marker = temp_dir() / "TOUCHED";
  std::filesystem::remove(marker);
  // A newline in the title would end gnuplot's string; the next line would be a command.
  const std::string grid =
      R"({"sweep": {"n": [8, 12]}, "plots": [{"kind": "settling_vs_n", "file": "s.png", )";
  const auto evil =
      write_config("evil.json", grid + R"("title": "x\nsystem \"touch )" + marker.string() + R"(\"\n"}]})");
  const auto csv = temp_dir() / "evil.csv", dir = temp_dir() / "evil-plots";
  const CliResult r = run_cli("sweep " + evil + " --out " + csv.string() + " --plots " + dir.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(evil + ": plots[0].title: "), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(marker));
  EXPECT_FALSE(std::filesystem::exists(csv));
  // Quotes, backslashes and a `command`: printable, accepted, and only text in the script.
  const auto odd = write_config("odd.json", grid + R"("title": "it's \"q\" C:\\dir\\ `touch )" +
                                                marker.string() + R"(` '' end"},
      {"kind": "validity_vs_bits", "file": "b.png", "title": "`touch )" +
                                                marker.string() + R"(` C:\\x \"q\""}]})");
  const CliResult ok = run_cli("sweep " + odd + " --out " + csv.string() + " --plots " + dir.string());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_FALSE(std::filesystem::exists(marker));
  // The title in gnuplot's double quotes (it has a single quote), \\, \" and \` escaped.
  const std::string title = R"(set title "it's \"q\" C:\\dir\\ \`touch )" + marker.string() + R"(\` '' end")";
  EXPECT_NE(slurp(dir / "s.gp").find(title + "\n"), std::string::npos) << slurp(dir / "s.gp");
  // Without one: in single quotes, where nothing is special.
  EXPECT_NE(slurp(dir / "b.gp").find("set title '`touch " + marker.string() + R"(` C:\x "q"')" + "\n"),
            std::string::npos)
      << slurp(dir / "b.gp");
  EXPECT_GT(std::filesystem::file_size(dir / "s.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir / "b.png"), 1000u);
}

TEST(CliSweep, NumberOutsideTheRangeOfADoubleIsBadInput) {
  const auto cfg = write_config("huge.json", R"({"sweep": {"n": [8]}, "settings": {"t_max_s": 1e400}})");
  const auto csv = temp_dir() / "huge.csv";
  const CliResult r = run_cli("sweep " + cfg + " --out " + csv.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(cfg + ": settings.t_max_s: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1e400"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(csv));
}

TEST(CliSweep, ASecondSweepOnTheSameCsvIsRefused) {
  // One run of several seconds (a 256 x 256 MOSFET array), then a second sweep on its CSV.
  const auto slow = write_config("slow.json", R"({"sweep": {"n": [256], "boundary": ["neumann"],
      "model": ["mosfet"], "map": [{"family": "random", "density": 0.15, "seed": 4}]}})");
  const auto csv = temp_dir() / "shared.csv";
  std::filesystem::remove(csv);
  const pid_t first = start_cli({"sweep", slow, "--out", csv.string(), "--jobs", "1"});
  ASSERT_GT(first, 0);
  // The header is written under the lock.
  const auto t0 = std::chrono::steady_clock::now();
  while (count_lines(csv) < 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const std::string before = slurp(csv);
  const auto t1 = std::chrono::steady_clock::now();
  const CliResult second = run_cli("sweep " + slow + " --out " + csv.string() + " --jobs 1");
  const double second_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  int status = 0;
  const bool first_running = ::waitpid(first, &status, WNOHANG) == 0;
  ::kill(first, SIGKILL);
  if (first_running) ::waitpid(first, &status, 0);
  EXPECT_TRUE(first_running) << "the first sweep ended before the second started";
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_NE(second.err.find(csv.string() + ": the CSV is in use by another sweep"), std::string::npos)
      << second.err;
  EXPECT_LT(second_s, 3.0);
  EXPECT_EQ(slurp(csv), before);
  // The lock went with the killed process: a sweep can take the CSV over.
  const auto quick = write_config("quick-shared.json", R"({"sweep": {"n": [8]}})");
  const CliResult third = run_cli("sweep " + quick + " --out " + csv.string());
  EXPECT_EQ(third.code, 0) << third.err;
}

TEST(CliSweep, BadConfigExitsTwoAndRunsNothing) {
  const auto cfg = write_config(
      "bad.json", R"({"sweep": {"n": [8, 16], "map": [{"family": "maze", "corridor_widht": 2}]}})");
  const auto out = temp_dir() / "bad.csv";
  const CliResult r = run_cli("sweep " + cfg + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sweep.map[0].corridor_widht"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto cfg2 = write_config("bad2.json", R"({"sweep": {"n": [8], "adc_bits": []}})");
  const CliResult r2 = run_cli("sweep " + cfg2 + " --out " + out.string());
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("sweep.adc_bits"), std::string::npos) << r2.err;
  EXPECT_EQ(run_cli("sweep " + (temp_dir() / "missing.json").string()).code, 2);
}

TEST(CliSweep, ResumeAfterSigkillEqualsAnUninterruptedRun) {
  // 12 runs of a few tenths of a second each (the MOSFET model and Neumann random maps).
  const auto cfg = write_config("resume.json", R"({"description": "resume test",
    "sweep": {"n": [24, 32, 40], "boundary": ["dirichlet", "neumann"], "model": ["mosfet"],
              "map": [{"family": "random", "density": 0.15, "seed": 4}], "adc_bits": [8, 11]}})");
  const auto full = temp_dir() / "full.csv", part = temp_dir() / "part.csv";
  std::filesystem::remove(full);
  std::filesystem::remove(part);
  const CliResult ref = run_cli("sweep " + cfg + " --out " + full.string() + " --jobs 2");
  ASSERT_EQ(ref.code, 0) << ref.err;
  ASSERT_EQ(count_lines(full), 13u);

  // Start the same sweep on one worker and kill it once some rows are written.
  const pid_t pid = start_cli({"sweep", cfg, "--out", part.string(), "--jobs", "1"});
  ASSERT_GE(pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (count_lines(part) < 4 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  const std::size_t lines_at_kill = count_lines(part);
  ASSERT_GE(lines_at_kill, 4u);
  ASSERT_LT(lines_at_kill, 13u) << "the kill came too late to test resume";
  // And a row cut in the middle of its write, as a kill inside write(2) would leave it.
  std::ofstream(part, std::ios::app) << "0123456789abcdef,feedface,32,neumann,,random";

  const CliResult resumed = run_cli("sweep " + cfg + " --out " + part.string() + " --jobs 2");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("cut a partially written last line"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("runs already done"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(13 - lines_at_kill) + " runs done now"), std::string::npos)
      << resumed.err;
  EXPECT_EQ(comparable_rows(part), comparable_rows(full));

  // A third start finds everything done and runs nothing; plots come from the CSV.
  const auto plots = temp_dir() / "plots";
  const CliResult again = run_cli("sweep " + cfg + " --out " + part.string() + " --plots " + plots.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("0 runs done now, 12 already present"), std::string::npos) << again.err;
  EXPECT_EQ(comparable_rows(part), comparable_rows(full));
  for (const char* png : {"sweep_settling.png", "sweep_validity_bits.png", "sweep_validity_mismatch.png",
                          "sweep_min_drop.png"}) {
    EXPECT_TRUE(std::filesystem::exists(plots / png)) << png;
    EXPECT_GT(std::filesystem::file_size(plots / png), 1000u) << png;
  }
  const std::string ex = slurp(plots / "sweep_exponents.csv");
  EXPECT_NE(ex.find("dirichlet"), std::string::npos) << ex;
}

TEST(CliSweep, PlotsOnlyRedrawsTheConfigsPlotsFromAnExistingCsv) {
  // 4 runs of a few milliseconds: N = 8, 12 x 8, 10 bits.
  const std::string grid = R"("sweep": {"n": [8, 12], "adc_bits": [8, 10]})";
  const auto cfg = write_config("plots.json", "{" + grid + R"(, "plots": [
      {"kind": "settling_vs_n", "file": "settle10.png", "where": {"adc_bits": 10}, "title": "ten bits"},
      {"kind": "validity_vs_bits", "file": "bits.png", "where": {"n": 12}, "series": ["n"]}]})");
  const auto csv = temp_dir() / "plots.csv", dir = temp_dir() / "plots-only";
  std::filesystem::remove(csv);
  std::filesystem::remove_all(dir);
  // --plots-only needs --plots, and a missing CSV is an error, not a run.
  EXPECT_EQ(run_cli("sweep " + cfg + " --out " + csv.string() + " --plots-only").code, 2);
  const CliResult none =
      run_cli("sweep " + cfg + " --out " + csv.string() + " --plots-only --plots " + dir.string());
  EXPECT_EQ(none.code, 2) << none.err;
  EXPECT_FALSE(std::filesystem::exists(csv));
  ASSERT_EQ(run_cli("sweep " + cfg + " --out " + csv.string()).code, 0);
  const std::string before = slurp(csv);
  const CliResult r =
      run_cli("sweep " + cfg + " --out " + csv.string() + " --plots-only --plots " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(csv), before);  // nothing ran, nothing appended
  EXPECT_EQ(r.err.find("runs done now"), std::string::npos) << r.err;
  for (const char* png : {"settle10.png", "bits.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / png)) << png;
    EXPECT_GT(std::filesystem::file_size(dir / png), 1000u) << png;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "sweep_settling.png"));  // the section replaces the defaults
  // settle10: the two 10-bit runs, one series, N = 8 and 12; bits: N = 12 at 8 and 10 bits.
  const std::string settle = slurp(dir / "settle10.dat"), bits = slurp(dir / "bits.dat");
  EXPECT_NE(slurp(dir / "settle10.gp").find("set title 'ten bits'"), std::string::npos);
  EXPECT_NE(settle.find("\n8 "), std::string::npos) << settle;
  EXPECT_NE(settle.find("\n12 "), std::string::npos) << settle;
  EXPECT_NE(bits.find("# N=12\n8 "), std::string::npos) << bits;
  EXPECT_NE(bits.find("\n10 "), std::string::npos) << bits;

  // A bad spec is refused (exit 2, the file and key named) before the CSV is read or written.
  const auto bad = write_config("plots-bad.json", "{" + grid + R"(, "plots": [
      {"kind": "validity_vs_n", "file": "x.png"}]})");
  const CliResult b = run_cli("sweep " + bad + " --out " + csv.string() + " --plots " + dir.string());
  EXPECT_EQ(b.code, 2) << b.err;
  EXPECT_NE(b.err.find("plots-bad.json: plots[0].kind: unknown plot kind"), std::string::npos) << b.err;
  EXPECT_EQ(slurp(csv), before);
}

// ADC in the loop: the same runs through the ideal quantiser and through the co-simulated chip
// (program, settle for the driver's bound, SAR burst readout, each run in its own process).
/// A sweep of `config` (written as NAME.json) run to a fresh NAME.csv with --jobs 2: exit 0 and
/// `rows` rows required; the table, the parsed config and each row by its run key.
struct SweepRun {
  sweep::CsvTable table;
  sweep::SweepConfig cfg;
  std::map<std::string, const std::vector<std::string>*> by_key;  ///< into table.rows
};
void run_sweep(const std::string& name, const std::string& config, std::size_t rows, SweepRun& out) {
  const auto cfg_path = write_config(name + ".json", config);
  const auto csv = temp_dir() / (name + ".csv");
  std::filesystem::remove(csv);
  const CliResult r = run_cli("sweep " + cfg_path + " --out " + csv.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  out.table = sweep::read_csv(csv.string());
  ASSERT_EQ(out.table.rows.size(), rows);
  out.cfg = sweep::load_sweep_config(cfg_path);
  for (const auto& row : out.table.rows) out.by_key[row[out.table.column("run_key")]] = &row;
}

// Both read-outs lie within delta = LSB/2 (settling tolerance: the ideal run reads at its
// half-LSB crossing, the chip after the driver's settle bound to half an LSB) + 5 sigma_kTC
// (the S/H's and Emulator::sample()'s noise, sigma = sqrt(kT/C); 5 sigma is exceeded with
// probability 5.7e-7 per cell) of the DC field, so both validities are at least the
// guaranteed validity G of that field (sweep_run.h) and differ by at most 100 - G.
TEST(CliSweep, CosimValidityWithinTheNoiseBoundOfTheIdealQuantiser) {
  SweepRun sr;
  run_sweep("cosim", R"({"sweep": {"n": [16], "boundary": ["dirichlet", "neumann"],
      "map": [{"family": "empty"}, {"family": "random", "density": 0.2, "seed": 1}],
      "process": ["2um", "65nm"], "adc_bits": [8, 10, 12], "adc": ["ideal", "cosim"]}})",
            48, sr);
  if (HasFatalFailure()) return;
  const sweep::CsvTable& t = sr.table;
  const sweep::SweepConfig& cfg = sr.cfg;
  const auto& by_key = sr.by_key;
  int compared = 0;
  for (const sweep::RunSpec& run : cfg.runs) {
    if (run.adc != sweep::AdcPath::Ideal) continue;
    sweep::RunSpec chip = run;
    chip.adc = sweep::AdcPath::Cosim;
    const auto* a = by_key.at(sweep::run_key(run, cfg.settings));
    const auto* b = by_key.at(sweep::run_key(chip, cfg.settings));
    ASSERT_EQ((*a)[t.column("status")], "ok");
    ASSERT_EQ((*b)[t.column("status")], "ok") << (*b)[t.column("status")];
    EXPECT_EQ((*a)[t.column("reachable_cells")], (*b)[t.column("reachable_cells")]);
    EXPECT_EQ((*a)[t.column("min_drop_volt")], (*b)[t.column("min_drop_volt")]);  // the same network
    const emulator::EmulatorParams p = sweep::emulator_params(run, cfg.settings);
    const Grid g = sweep::run_grid(
        run, run.boundary == BoundaryMix::Neumann ? CellKind::NeumannObstacle : CellKind::DirichletObstacle);
    emulator::Emulator dc(g, p);
    const double lsb = p.process.v_high_volt / std::ldexp(1.0, run.adc_bits);
    const double sigma = std::sqrt(1.380649e-23 * p.process.temperature_kelvin / p.process.c_node_farad);
    const double guaranteed =
        sweep::guaranteed_validity_percent(g, dc.dc_voltages(), lsb, lsb / 2 + 5 * sigma);
    const double va = std::stod((*a)[t.column("validity_percent")]),
                 vb = std::stod((*b)[t.column("validity_percent")]);
    const std::string what = run.process + " " + to_string(run.boundary).data() + " " + run.map.label() +
                             " B=" + std::to_string(run.adc_bits);
    EXPECT_GE(va, guaranteed - 1e-9) << what;
    EXPECT_GE(vb, guaranteed - 1e-9) << what;
    EXPECT_LE(std::abs(va - vb), 100.0 - guaranteed + 1e-9) << what;
    std::printf("| %s | %.1f | %.1f | %.1f |\n", what.c_str(), va, vb, guaranteed);
    ++compared;
  }
  EXPECT_EQ(compared, 24);
}

// Goal expansion in a sweep (chip/complete.h): the complete rows reach 100% of the cells the
// test's own breadth-first search finds (the run's grid), in at least one round each, with a
// clock time; their single-settle twins keep their own validity and no rounds.
TEST(CliSweep, CompleteRowsResolveEveryReachableCell) {
  SweepRun sr;
  run_sweep("complete", R"({"sweep": {"n": [16, 64],
      "map": [{"family": "random", "density": 0.2, "seed": 3}, {"family": "maze", "corridor_width": 3}],
      "process": ["2um", "65nm"], "adc_bits": [8], "adc": ["cosim"], "complete": [false, true]}})",
            16, sr);
  if (HasFatalFailure()) return;
  const sweep::CsvTable& t = sr.table;
  const sweep::SweepConfig& cfg = sr.cfg;
  const auto& by_key = sr.by_key;
  for (const sweep::RunSpec& run : cfg.runs) {
    const auto& row = *by_key.at(sweep::run_key(run, cfg.settings));
    ASSERT_EQ(row[t.column("status")], "ok") << row[t.column("status")];
    EXPECT_EQ(row[t.column("complete")], run.complete ? "1" : "0");
    if (!run.complete) {
      EXPECT_EQ(row[t.column("rounds")], "");
      continue;
    }
    // the reachable free cells, goals excluded, by a breadth-first search of the run's grid
    const Grid g = sweep::run_grid(run, CellKind::DirichletObstacle);
    std::vector<char> seen(static_cast<std::size_t>(g.size()), 0);
    std::vector<Index> queue;
    for (Index c = 0; c < g.size(); ++c)
      if (g[c] == CellKind::Goal) seen[static_cast<std::size_t>(c)] = 1, queue.push_back(c);
    Index reachable = 0;
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (int a = 0; a < 2; ++a)
        for (int d : {-1, 1}) {
          const Index nb = g.shape().neighbor(queue[q], a, d);
          if (nb < 0 || is_blocked(g[nb]) || seen[static_cast<std::size_t>(nb)]) continue;
          seen[static_cast<std::size_t>(nb)] = 1;
          queue.push_back(nb);
          ++reachable;
        }
    const std::string what = run.process + " " + run.map.label() + " n=" + std::to_string(run.n);
    EXPECT_EQ(std::stol(row[t.column("reachable_cells")]), reachable) << what;
    EXPECT_EQ(std::stod(row[t.column("validity_percent")]), 100.0) << what;
    EXPECT_GE(std::stol(row[t.column("rounds")]), 1) << what;
    EXPECT_GT(std::stod(row[t.column("chip_time_s")]), 0.0) << what;
  }
}

TEST(CliSweep, FailingCosimChildIsAnErrorRow) {
  const auto cfg = write_config("cosim-fail.json",
                                R"({"sweep": {"n": [16], "adc_bits": [8, 10], "adc": ["ideal", "cosim"]}})");
  const auto csv = temp_dir() / "cosim-fail.csv";
  std::filesystem::remove(csv);
  // /bin/false as the child: exits 1 and prints nothing.
  const CliResult r = run_command("HFGRID_SWEEP_CHILD=/bin/false " + std::string(HFGRID_BIN) + " sweep " +
                                  cfg + " --out " + csv.string() + " --jobs 2");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("2 errors"), std::string::npos) << r.err;
  const sweep::CsvTable t = sweep::read_csv(csv.string());
  ASSERT_EQ(t.rows.size(), 4u);
  int errors = 0;
  for (const auto& row : t.rows) {
    const std::string& st = row[t.column("status")];
    if (row[t.column("adc")] == "ideal") {
      EXPECT_EQ(st, "ok");
      continue;
    }
    ++errors;
    EXPECT_EQ(st.rfind("error: cosim child (hfgrid sweep " + cfg + " --cosim-run " +
                           row[t.column("run_key")] + ") exited with status 1",
                       0),
              0u)
        << st;
    EXPECT_EQ(row[t.column("validity_percent")], "");
  }
  EXPECT_EQ(errors, 2);
}

}  // namespace
}  // namespace hfgrid::test
