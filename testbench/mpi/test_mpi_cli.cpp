// `mpirun -np 2 hfgrid solve --mpi ...` as a user runs it: the JSON (ranks, per-rank timings), the
// field file against the single-process CHOLMOD field of `hfgrid solve`, the planner reading that
// file, and bad input on one rank stopping both with one error (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.h"
#include "hfgrid/core/grid.h"
#include "hfgrid/core/npy.h"

namespace hfgrid::test {
namespace {

const std::string kBerlin = std::string(HFGRID_SHARED_DIR) + "/data/maps/movingai/Berlin_1_256.map";

CliResult run_mpi(const std::string& args, int ranks = 2) {
  return run_command(std::string(HFGRID_MPIEXEC) + " -np " + std::to_string(ranks) + " --oversubscribe " +
                     HFGRID_BIN + " " + args);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// max |u - u_ref| / max |u_ref| with u = 1 - phi of two phi files.
double field_diff(const std::string& a, const std::string& ref) {
  const auto pa = read_npy_field(a), pr = read_npy_field(ref);
  if (pa.size() != pr.size()) return 1e300;
  double scale = 1e-300, diff = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    scale = std::max(scale, std::abs(1.0 - pr[i]));
    diff = std::max(diff, std::abs(pa[i] - pr[i]));
  }
  return diff / scale;
}

TEST(MpiCli, SolveReportsRanksTimingsAndMatchesCholmod) {
  const auto dir = temp_dir();
  const std::string field = (dir / "mpi.npy").string(), ref = (dir / "ref.npy").string();
  const auto r =
      run_mpi("solve --mpi --map " + kBerlin + " --goal 231,224 --tol 1e-12 --json --out " + field);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"method", "bc", "converged", "status", "reason", "iterations", "residual",
                          "solve_s", "cells", "free_cells", "ranks", "per_rank"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["ranks"], 2);
  EXPECT_EQ(j["method"], "hypre-struct-pfmg-pcg");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["cells"], 256 * 256);
  ASSERT_EQ(j["per_rank"].size(), 2u);
  long cells = 0, unknowns = 0;
  for (int rank = 0; rank < 2; ++rank) {
    const auto& p = j["per_rank"][static_cast<std::size_t>(rank)];
    EXPECT_EQ(p["rank"], rank);
    for (const char* t : {"assemble_s", "setup_s", "solve_s", "write_s"}) {
      EXPECT_GE(p[t].get<double>(), 0.0) << t;
      EXPECT_LT(p[t].get<double>(), 60.0) << t;
    }
    EXPECT_GT(p["solve_s"].get<double>(), 0.0);
    cells += p["cells"].get<long>();
    unknowns += p["unknowns"].get<long>();
  }
  EXPECT_EQ(cells, 256 * 256);
  EXPECT_EQ(unknowns, j["unknowns"].get<long>());
  EXPECT_EQ(count(r.err, "hypre-struct-pfmg-pcg on 2 ranks"), 1u) << r.err;  // rank 0 alone talks

  const auto s = run_cli("solve --map " + kBerlin + " --goal 231,224 --method cholmod --json --out " + ref);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["free_cells"], j["free_cells"]);
  EXPECT_LT(field_diff(field, ref), 1e-8);

  // The planner plans on the distributed field as on the single-process one.
  const auto pm =
      run_cli("plan --map " + kBerlin + " --goal 231,224 --start 233,225 --field " + field + " --json");
  const auto pr =
      run_cli("plan --map " + kBerlin + " --goal 231,224 --start 233,225 --field " + ref + " --json");
  ASSERT_EQ(pr.code, 0) << pr.err;
  ASSERT_EQ(pm.code, 0) << pm.err;
  const auto jm = nlohmann::json::parse(pm.out), jr = nlohmann::json::parse(pr.out);
  EXPECT_EQ(jm["reached"], true);
  EXPECT_NEAR(jm["length"].get<double>(), jr["length"].get<double>(), 1e-6);
}

TEST(MpiCli, FourDimensionalGridUsesBoomerAmgAndMatchesCholmod) {
  const auto dir = temp_dir();
  Grid g{GridShape({8, 7, 6, 5})};
  for (Index c = 0; c < g.size(); c += 7) g[c] = CellKind::DirichletObstacle;
  const std::string map = (dir / "grid4.npy").string(), field = (dir / "f4.npy").string(),
                    ref = (dir / "r4.npy").string();
  write_npy_grid(map, g);
  const auto r =
      run_mpi("solve --mpi --map " + map + " --periodic 0 --goal 3,3,3,2 --tol 1e-12 --json --out " + field);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["method"], "hypre-ij-boomeramg-pcg");
  const auto s = run_cli("solve --map " + map + " --periodic 0 --goal 3,3,3,2 --out " + ref);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_LT(field_diff(field, ref), 1e-8);

  const auto bad = run_mpi("solve --mpi --mpi-solver struct --map " + map + " --goal 3,3,3,2");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(count(bad.err, "hfgrid: error:"), 1u) << bad.err;
  EXPECT_NE(bad.err.find("struct"), std::string::npos) << bad.err;
}

TEST(MpiCli, MalformedMapOnOneRankStopsBothWithOneError) {
  const auto dir = temp_dir();
  const std::string bad = (dir / "bad.map").string();
  std::ofstream(bad) << "type octile\nheight 3\nwidth 3\nmap\n...\n.Z.\n...\n";  // 'Z' is no map character
  // MPMD: rank 0 reads the good map, rank 1 the bad one (one rank's view of a broken file system).
  const auto r = run_command(std::string(HFGRID_MPIEXEC) + " --oversubscribe -np 1 " + HFGRID_BIN +
                             " solve --mpi --map " + kBerlin + " --goal 231,224 : -np 1 " + HFGRID_BIN +
                             " solve --mpi --map " + bad + " --goal 231,224");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count(r.err, "hfgrid: error:"), 1u) << r.err;
  EXPECT_NE(r.err.find("rank 1: " + bad), std::string::npos) << r.err;
}

TEST(MpiCli, GridTooLargeForTheRanksMemoryStopsWithOneError) {
  const auto r =
      run_mpi("solve --mpi --mpi-memory-per-rank 0.01 --map " + kBerlin + " --goal 231,224 --json");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count(r.err, "hfgrid: error:"), 1u) << r.err;
  EXPECT_NE(r.err.find("MiB"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(MpiCli, MpiOptionsNeedMpi) {
  const auto r = run_cli("solve --mpi-solver boomeramg --map " + kBerlin + " --goal 231,224");
  EXPECT_EQ(r.code, 2) << r.err;
}

}  // namespace
}  // namespace hfgrid::test
