// The distributed solve path against single-process references: CHOLMOD through hfgrid::core
// (compute_field, assemble_laplace) for fields and unknown sets, brute-force cell counts for the
// partition, the core's .npy writer for the parallel file. Run under `mpirun -np 2`.
#include <gtest/gtest.h>
#include <mpi.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "hfgrid/core/error.h"
#include "hfgrid/core/field.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/map_io.h"
#include "hfgrid/core/npy.h"
#include "hfgrid/distributed/consensus.h"
#include "hfgrid/distributed/distributed_field.h"
#include "hfgrid/distributed/distributed_system.h"
#include "hfgrid/distributed/halo_exchange.h"
#include "hfgrid/distributed/local_block.h"
#include "hfgrid/distributed/mpi_session.h"
#include "hfgrid/distributed/parallel_npy.h"
#include "private_temp.h"

namespace hfgrid::distributed {
namespace {

const MPI_Comm kWorld = MPI_COMM_WORLD;

Grid random_grid(std::vector<Index> extents, std::vector<bool> periodic, double density, std::uint64_t seed,
                 double neumann_share = 0.0) {
  Grid g{GridShape(std::move(extents), std::move(periodic))};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (Index c = 0; c < g.size(); ++c)
    if (uni(rng) < density)
      g[c] = uni(rng) < neumann_share ? CellKind::NeumannObstacle : CellKind::DirichletObstacle;
  return g;
}

// Makes the first free cell at or after linear index `near` a goal.
void put_goal(Grid& g, Index near) {
  for (Index c = near; c < near + g.size(); ++c)
    if (g[c % g.size()] == CellKind::Free) {
      g[c % g.size()] = CellKind::Goal;
      return;
    }
}

double max_rel_diff(const std::vector<double>& a, const std::vector<double>& ref) {
  if (a.size() != ref.size()) return 1e300;
  double scale = 1e-300, diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    scale = std::max(scale, std::abs(ref[i]));
    diff = std::max(diff, std::abs(a[i] - ref[i]));
  }
  return diff / scale;
}

struct Comparison {
  double err = 1e300;  ///< max |u - u_ref| / max |u_ref| over all cells (same on every rank)
  SolveReport report;
  DistributedFieldResult result;
};

// The distributed field against the single-process CHOLMOD field of hfgrid::compute_field.
Comparison compare_with_cholmod(const Grid& grid, BoundaryMix mix, double k, HypreMethod method) {
  SolverParams params;
  params.tol = 1e-12;
  Comparison c{1e300, {}, compute_field(kWorld, grid, mix, k, method, params)};
  c.report = c.result.report;
  const auto full = gather_field(kWorld, c.result.partition, c.result.u);
  if (comm_rank(kWorld) == 0) {
    const FieldResult ref = hfgrid::compute_field(grid, mix, k, Method::Cholmod);
    c.err = max_rel_diff(full, ref.field.u);
  }
  MPI_Bcast(&c.err, 1, MPI_DOUBLE, 0, kWorld);
  return c;
}

Grid berlin() {
  Grid g = read_movingai_map(std::string(HFGRID_SHARED_DIR) + "/data/maps/movingai/Berlin_1_256.map");
  std::vector<std::string> warnings;
  place_goals(g, {Coord{231, 224}}, warnings);
  return g;
}

// A file in a folder shared by all ranks: rank 0's private temporary folder (private_temp.h),
// its name broadcast to the others (the ranks run as one user on one machine).
std::string shared_temp(const std::string& stem) {
  int rank = 0;
  MPI_Comm_rank(kWorld, &rank);
  std::string dir = rank == 0 ? test::process_temp_dir().string() : std::string();
  int length = static_cast<int>(dir.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, kWorld);
  dir.resize(static_cast<std::size_t>(length));
  MPI_Bcast(dir.data(), length, MPI_CHAR, 0, kWorld);
  return dir + "/" + stem;
}

// ---- the partition ----

TEST(Partition, BlocksTileTheGridOnce) {
  const std::vector<GridShape> shapes = {GridShape({40, 24}), GridShape({7, 5, 3}, {true, false, false}),
                                         GridShape({6, 5, 4, 3}), GridShape({11})};
  for (const auto& shape : shapes)
    for (int ranks = 1; ranks <= 12; ++ranks) {
      if (ranks > shape.size()) continue;
      try {
        const BlockPartition part(shape, ranks);
        int product = 1;
        for (int p : part.procs()) product *= p;
        EXPECT_EQ(product, ranks) << shape.to_string();
        std::vector<int> seen(static_cast<std::size_t>(shape.size()), 0);
        for (int r = 0; r < ranks; ++r) {
          const Box b = part.box(r);
          for (Index c = 0; c < shape.size(); ++c) {
            const Coord x = shape.coord(c);
            if (b.contains(x)) {
              ++seen[static_cast<std::size_t>(c)];
              EXPECT_EQ(part.owner(x), r) << shape.to_string() << " cell " << c;
            }
          }
        }
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; })) << shape.to_string();
      } catch (const InputError&) {
        // Allowed only when no factorisation fits: a rank count with a prime factor above every extent.
        int r = ranks;
        bool fits = true;
        for (int p = 2; p <= r; ++p)
          while (r % p == 0) {
            r /= p;
            bool any = false;
            for (Index e : shape.extents()) any = any || p <= e;
            fits = fits && any;
          }
        EXPECT_FALSE(fits) << shape.to_string() << " on " << ranks << " ranks";
      }
    }
  EXPECT_THROW(BlockPartition(GridShape({4, 4}), 7), InputError);
  // The 2-rank split of a square map halves the slow axis (rows stay contiguous).
  EXPECT_EQ(BlockPartition(GridShape({256, 256}), 2).procs(), (std::vector<int>{1, 2}));
}

// ---- fields against CHOLMOD ----

TEST(Field2D, StreetMapStructMatchesCholmod) {
  ASSERT_EQ(comm_size(kWorld), 2);
  const auto c = compare_with_cholmod(berlin(), BoundaryMix::Dirichlet, 0.5, HypreMethod::Struct);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_LT(c.err, 1e-8);
  EXPECT_LE(c.report.residual, 1e-12 * 100);
}

TEST(Field2D, StreetMapBoomerAmgMixedMatchesCholmod) {
  const auto c = compare_with_cholmod(berlin(), BoundaryMix::Mixed, 0.5, HypreMethod::BoomerAmg);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field2D, StreetMapNeumannAutoMatchesCholmod) {
  const auto c = compare_with_cholmod(berlin(), BoundaryMix::Neumann, 0.5, HypreMethod::Auto);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_EQ(c.report.method, "hypre-ij-boomeramg-pcg");  // auto: Neumann obstacles go to BoomerAMG
  EXPECT_LT(c.err, 1e-8);
}

Grid periodic_3d(Index periodic_extent, double neumann_share) {
  Grid g = random_grid({periodic_extent, 20, 12}, {true, false, false}, 0.2, 7, neumann_share);
  put_goal(g, 5 + periodic_extent * (10 + 20 * 6));
  return g;
}

TEST(Field3DPeriodic, StructPfmgMatchesCholmod) {
  // Periodic axis 0 with a non-power-of-two extent, Dirichlet obstacles: PFMG.
  const auto c = compare_with_cholmod(periodic_3d(30, 0.0), BoundaryMix::Given, 0.5, HypreMethod::Struct);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_EQ(c.report.method, "hypre-struct-pfmg-pcg");
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field3DPeriodic, StructWithNeumannObstaclesUsesSmgAndMatchesCholmod) {
  const auto c = compare_with_cholmod(periodic_3d(16, 0.3), BoundaryMix::Given, 0.5, HypreMethod::Struct);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_EQ(c.report.method, "hypre-struct-smg-pcg");
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field3DPeriodic, NeumannWithNonPowerOfTwoPeriodStructRefusedAutoUsesBoomerAmg) {
  const Grid g = periodic_3d(30, 0.3);
  EXPECT_THROW(compute_field(kWorld, g, BoundaryMix::Given, 0.5, HypreMethod::Struct), InputError);
  const auto c = compare_with_cholmod(g, BoundaryMix::Given, 0.5, HypreMethod::Auto);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_EQ(c.report.method, "hypre-ij-boomeramg-pcg");
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field3DPeriodic, BoomerAmgTwoPeriodicAxesMatchesCholmod) {
  Grid g = random_grid({16, 18, 14}, {true, false, true}, 0.2, 11);
  put_goal(g, 0);
  const auto c = compare_with_cholmod(g, BoundaryMix::Dirichlet, 0.5, HypreMethod::BoomerAmg);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field3DPeriodic, ShortPeriodicAxesMatchCholmod) {
  // Extent 2 links a cell twice to the same neighbour, extent 1 to itself (no link).
  Grid g = random_grid({2, 9, 1}, {true, false, true}, 0.15, 3);
  put_goal(g, 4);
  for (auto m : {HypreMethod::Struct, HypreMethod::BoomerAmg}) {
    const auto c = compare_with_cholmod(g, BoundaryMix::Dirichlet, 0.5, m);
    EXPECT_TRUE(c.report) << c.report.reason;
    EXPECT_LT(c.err, 1e-8) << to_string(m);
  }
}

TEST(Field4D, BoomerAmgMatchesCholmod) {
  Grid g = random_grid({12, 10, 8, 7}, {true, false, false, true}, 0.2, 5);
  put_goal(g, 6 + 12 * (5 + 10 * (4 + 8 * 3)));
  const auto c = compare_with_cholmod(g, BoundaryMix::Dirichlet, 0.5, HypreMethod::BoomerAmg);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field4D, BoomerAmgMixedMatchesCholmod) {
  Grid g = random_grid({9, 8, 7, 6}, {false, true, false, false}, 0.25, 9);
  put_goal(g, 100);
  put_goal(g, 2000);
  const auto c = compare_with_cholmod(g, BoundaryMix::Mixed, 0.3, HypreMethod::BoomerAmg);
  EXPECT_TRUE(c.report) << c.report.reason;
  EXPECT_LT(c.err, 1e-8);
}

TEST(Field4D, StructRefusesFourAxesOnEveryRank) {
  Grid g = random_grid({4, 4, 4, 4}, {}, 0.0, 1);
  put_goal(g, 0);
  EXPECT_THROW(compute_field(kWorld, g, BoundaryMix::Dirichlet, 0.5, HypreMethod::Struct), InputError);
}

// ---- which free cells are unknowns, against hfgrid::assemble_laplace ----

TEST(Components, UnknownsAndFloatingCellsMatchCoreAssembly) {
  const int rank = comm_rank(kWorld);
  struct Case {
    std::vector<Index> extents;
    std::vector<bool> periodic;
    double density, neumann;
  };
  const std::vector<Case> cases = {{{40, 40}, {}, 0.45, 0.5},
                                   {{40, 40}, {true, true}, 0.45, 0.8},
                                   {{15, 12, 10}, {false, true, false}, 0.5, 0.7},
                                   {{6, 6, 5, 5}, {true, false, false, false}, 0.5, 0.9}};
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      Grid g = random_grid(cases[i].extents, cases[i].periodic, cases[i].density, seed, cases[i].neumann);
      put_goal(g, static_cast<Index>(seed * 37));
      const LaplaceSystem ref = assemble_laplace(g);
      const BlockPartition part(g.shape(), comm_size(kWorld));
      const LocalBlock block(part, rank, g);
      const HaloExchange halo(kWorld, block);
      const DistributedSystem sys = build_distributed_system(kWorld, block, halo);
      EXPECT_EQ(sys.global_unknowns, ref.unknowns()) << "case " << i << " seed " << seed;
      EXPECT_EQ(sys.global_floating, ref.floating_cells) << "case " << i << " seed " << seed;
      // Cell by cell: the same cells are unknowns.
      const Box box = part.box(rank);
      Coord x = box.lo;
      for (std::size_t k = 0; k < block.own_cells().size(); ++k) {
        const bool mine = sys.unknown_id[static_cast<std::size_t>(block.own_cells()[k])] >= 0;
        const bool core = ref.unknown_of_cell[static_cast<std::size_t>(g.shape().index(x))] >= 0;
        EXPECT_EQ(mine, core) << "case " << i << " seed " << seed << " cell " << format_coord(x);
        for (int a = 0; a < g.dims(); ++a) {
          const auto ua = static_cast<std::size_t>(a);
          if (++x[ua] < box.hi[ua]) break;
          x[ua] = box.lo[ua];
        }
      }
    }
}

TEST(Components, CorridorAcrossTheBlockBoundaryCarriesFlow) {
  // A free snake enclosed by Neumann walls crosses the rank boundary (y = 5) four times; only its
  // far end, on the other rank's side, touches a goal. Every snake cell is an unknown; a sealed
  // pocket next to it is floating.
  Grid g{GridShape({9, 10})};
  for (auto& c : g.cells()) c = CellKind::NeumannObstacle;
  for (Index y = 1; y <= 8; ++y)
    for (Index x : {1, 3, 5, 7}) g.set(Coord{x, y}, CellKind::Free);
  for (Index x : {2, 6}) g.set(Coord{x, 8}, CellKind::Free);
  g.set(Coord{4, 1}, CellKind::Free);
  g.set(Coord{7, 1}, CellKind::Goal);
  g.set(Coord{7, 2}, CellKind::Free);
  const LaplaceSystem ref = assemble_laplace(g);
  const BlockPartition part(g.shape(), comm_size(kWorld));
  const LocalBlock block(part, comm_rank(kWorld), g);
  const HaloExchange halo(kWorld, block);
  const DistributedSystem sys = build_distributed_system(kWorld, block, halo);
  EXPECT_EQ(sys.global_unknowns, ref.unknowns());
  EXPECT_EQ(sys.global_floating, ref.floating_cells);
  EXPECT_EQ(ref.floating_cells, 0);  // the whole snake flows
  EXPECT_EQ(sys.global_unknowns, g.count(CellKind::Free));
}

// ---- bad input stops every rank with one error ----

TEST(BadInput, MalformedMapOnOneRankStopsAllRanks) {
  const int rank = comm_rank(kWorld);
  const std::string good = shared_temp("good.map"), bad = shared_temp("bad.map");
  if (rank == 0) {
    std::ofstream(good) << "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n";
    std::ofstream(bad) << "type octile\nheight 2\nwidth 3\nmap\n...\n.@\n";  // a short row
  }
  MPI_Barrier(kWorld);
  const std::string mine = rank == 1 ? bad : good;
  try {
    load_grid_everywhere(kWorld, [&] { return read_movingai_map(mine); });
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rank 1: "), std::string::npos) << what;
    EXPECT_NE(what.find(bad), std::string::npos) << what;
  }
  MPI_Barrier(kWorld);
  if (rank == 0) {
    std::filesystem::remove(good);
    std::filesystem::remove(bad);
  }
}

TEST(BadInput, RanksThatLoadDifferentGridsStop) {
  const int rank = comm_rank(kWorld);
  EXPECT_THROW(load_grid_everywhere(kWorld,
                                    [&] {
                                      Grid g{GridShape({5, 4})};
                                      if (rank == 1) g[7] = CellKind::DirichletObstacle;
                                      return g;
                                    }),
               InputError);
}

TEST(BadInput, GridTooLargeForOneRanksMemoryStopsAllRanks) {
  const int rank = comm_rank(kWorld);
  DistributedOptions opts;
  opts.memory_per_rank_bytes = rank == 1 ? 1000.0 : 1e12;  // rank 1 has 1 kB
  try {
    compute_field(kWorld, berlin(), BoundaryMix::Dirichlet, 0.5, HypreMethod::Struct, {}, opts);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rank 1: "), std::string::npos) << what;
    EXPECT_NE(what.find("MiB"), std::string::npos) << what;
  }
}

TEST(BadInput, FailureOnRankZeroOnlyReachesRankOne) {
  const int rank = comm_rank(kWorld);
  try {
    collectively(kWorld, [&] {
      if (rank == 0) throw std::runtime_error("boom");
    });
    ADD_FAILURE() << "no error";
  } catch (const InputError&) {
    ADD_FAILURE() << "a runtime error is not bad input";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "rank 0: boom");
  }
}

TEST(BadInput, UnwritableFieldFileStopsAllRanks) {
  const BlockPartition part(GridShape({6, 4}), comm_size(kWorld));
  const std::vector<double> values(static_cast<std::size_t>(part.box(comm_rank(kWorld)).size()), 0.5);
  EXPECT_THROW(write_npy_field_parallel(kWorld, "/nonexistent-hfgrid-dir/field.npy", part, values),
               InputError);
}

// ---- the parallel .npy against the core's writer ----

TEST(ParallelNpy, SameBytesAsTheCoreWriter) {
  const int rank = comm_rank(kWorld);
  for (const GridShape& shape : {GridShape({7, 5, 3}), GridShape({11}), GridShape({6, 2, 3, 2})}) {
    const BlockPartition part(shape, comm_size(kWorld));
    const Box box = part.box(rank);
    // Each rank's values: the cell's linear index + 0.25, in box order.
    std::vector<double> own;
    Coord x = box.lo;
    for (Index i = 0; i < box.size(); ++i) {
      own.push_back(static_cast<double>(shape.index(x)) + 0.25);
      for (int a = 0; a < shape.dims(); ++a) {
        const auto ua = static_cast<std::size_t>(a);
        if (++x[ua] < box.hi[ua]) break;
        x[ua] = box.lo[ua];
      }
    }
    const std::string path = shared_temp("par.npy"), ref_path = shared_temp("ref.npy");
    if (rank == 0) std::ofstream(path) << std::string(5000, 'x');  // a longer old file is truncated
    MPI_Barrier(kWorld);
    write_npy_field_parallel(kWorld, path, part, own);
    const auto gathered = gather_field(kWorld, part, own);
    if (rank == 0) {
      std::vector<double> expect(static_cast<std::size_t>(shape.size()));
      for (Index c = 0; c < shape.size(); ++c)
        expect[static_cast<std::size_t>(c)] = static_cast<double>(c) + 0.25;
      EXPECT_EQ(gathered, expect);
      write_npy_field(ref_path, shape, expect);
      std::vector<Index> extents;
      EXPECT_EQ(read_npy_field(path, &extents), expect);
      EXPECT_EQ(extents, shape.extents());
      std::ifstream a(path, std::ios::binary), b(ref_path, std::ios::binary);
      std::stringstream sa, sb;
      sa << a.rdbuf();
      sb << b.rdbuf();
      EXPECT_EQ(sa.str(), sb.str()) << shape.to_string();
      std::filesystem::remove(path);
      std::filesystem::remove(ref_path);
    }
    MPI_Barrier(kWorld);
  }
}

}  // namespace
}  // namespace hfgrid::distributed
