#include "hfgrid/distributed/distributed_field.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "hfgrid/core/error.h"
#include "hfgrid/core/hash.h"
#include "hfgrid/distributed/consensus.h"
#include "hfgrid/distributed/distributed_system.h"
#include "hfgrid/distributed/halo_exchange.h"
#include "hfgrid/distributed/local_block.h"
#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

namespace {

// FNV-1a 64 (core/hash.h) over the grid's shape, periodicity and cell codes: each 64-bit value as
// its 8 bytes little-endian, then one byte per cell. Only compared between the ranks of one run
// (load_grid_everywhere), never stored.
std::uint64_t grid_hash(const Grid& grid) {
  std::uint64_t h = kFnv64Offset;
  auto mix = [&h](std::uint64_t v) {
    char bytes[8];
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xff);
    h = fnv1a64(std::string_view(bytes, sizeof bytes), h);
  };
  mix(static_cast<std::uint64_t>(grid.dims()));
  for (int a = 0; a < grid.dims(); ++a) {
    mix(static_cast<std::uint64_t>(grid.shape().extent(a)));
    mix(grid.shape().periodic(a) ? 1 : 0);
  }
  for (CellKind c : grid.cells()) {
    const char code = static_cast<char>(cell_kind_code(c));
    h = fnv1a64(std::string_view(&code, 1), h);
  }
  return h;
}

// The node's available memory (MemAvailable of /proc/meminfo), bytes; infinity when unknown.
double available_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0.0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024.0;
  return std::numeric_limits<double>::infinity();
}

std::string megabytes(double bytes) {
  std::ostringstream s;
  s.precision(4);
  s << bytes / 1048576.0 << " MiB";
  return s.str();
}

}  // namespace

Grid load_grid_everywhere(MPI_Comm comm, const std::function<Grid()>& load) {
  std::optional<Grid> grid;
  collectively(comm, [&] { grid.emplace(load()); });
  const int size = comm_size(comm);
  std::uint64_t mine = grid_hash(*grid);
  std::vector<std::uint64_t> all(static_cast<std::size_t>(size));
  MPI_Allgather(&mine, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, comm);
  std::string differ;
  for (int r = 1; r < size; ++r)
    if (all[static_cast<std::size_t>(r)] != all[0]) differ += (differ.empty() ? "" : ",") + std::to_string(r);
  if (!differ.empty())
    throw InputError(
        "the ranks loaded different grids: rank(s) " + differ +
        " differ from rank 0 (the map file changed while loading, or the ranks see different files)");
  return std::move(*grid);
}

double estimate_rank_bytes(Index cells, int dims, HypreMethod method) {
  // Per own cell: cell codes (1 byte), local labels, global labels and unknown ids (8 each),
  // the own-cell list and the field (8 each), and hypre. The hypre figures are fitted to peak
  // resident sizes measured here (docs/scale-out.md): PFMG-PCG stores the (2n+1)-point stencil
  // (8 bytes an entry) on every cell of the box, its staging copy, a Galerkin hierarchy of about
  // the fine size and ~10 vectors; BoomerAMG-PCG stores CSR rows (12 bytes an entry) through an
  // IJ staging copy, a hierarchy with operator complexity ~2.5 plus interpolation, and ~15 vectors.
  const double stencil = 2.0 * dims + 1.0;
  const double block = 1.0 + 8.0 * 5.0;
  const bool structured = method == HypreMethod::Struct || (method == HypreMethod::Auto && dims <= 3);
  const double hypre = structured ? 8.0 * stencil * 4.0 + 8.0 * 10.0 : 12.0 * stencil * 6.0 + 8.0 * 15.0;
  return static_cast<double>(cells) * (block + hypre);
}

DistributedFieldResult compute_field(MPI_Comm comm, const Grid& grid, BoundaryMix mix, double k,
                                     HypreMethod method, const SolverParams& params,
                                     const DistributedOptions& options) {
  const int rank = comm_rank(comm), size = comm_size(comm);
  std::optional<BlockPartition> partition;
  collectively(comm, [&] {
    if (!(k >= 0.0 && k <= 1.0)) throw InputError("--k: must lie in [0, 1], got " + std::to_string(k));
    if (method == HypreMethod::Struct) parse_hypre_method("struct", grid.dims());  // throws beyond 3-D
    partition.emplace(grid.shape(), size);
  });
  DistributedFieldResult res{*partition, {}, {}, 0, 0, 0, {}, 0.0};
  const Box box = partition->box(rank);
  res.free_cells = grid.count(CellKind::Free);
  res.rank_report.rank = rank;
  res.rank_report.cells = box.size();
  res.estimated_bytes = estimate_rank_bytes(box.size(), grid.dims(), method);
  const int node_ranks = ranks_on_node(comm);
  collectively(comm, [&] {
    const double budget =
        options.memory_per_rank_bytes > 0.0 ? options.memory_per_rank_bytes : available_bytes() / node_ranks;
    if (res.estimated_bytes > budget)
      throw InputError("grid " + grid.shape().to_string() + ": this rank's block of " +
                       std::to_string(box.size()) + " cells needs about " + megabytes(res.estimated_bytes) +
                       ", more than the " + megabytes(budget) +
                       " available per rank; use more ranks (or set the memory per rank)");
  });

  res.report.status = SolveStatus::Converged;
  auto solve_one = [&](CellKind obstacle) {
    const double t0 = wall_seconds();
    std::optional<LocalBlock> block;
    collectively(comm, [&] {
      block.emplace(*partition, rank, grid);
      if (obstacle != CellKind::Free) block->set_obstacle_kind(obstacle);
    });
    const HaloExchange halo(comm, *block);
    const DistributedSystem sys = build_distributed_system(comm, *block, halo);
    res.rank_report.times.assemble_s += wall_seconds() - t0;
    std::vector<double> u;
    SolveReport rep;
    collectively(comm,
                 [&] { rep = solve_hypre(comm, *block, sys, method, params, u, res.rank_report.times); });
    for (std::size_t i = 0; i < u.size(); ++i)  // u = 1 on goals (scatter_field of laplace_system.h)
      if (block->code(block->own_cells()[i]) == cell_kind_code(CellKind::Goal)) u[i] = 1.0;
    // Combined as compute_field does (field.cpp).
    res.report.method = rep.method;
    res.report.iterations += rep.iterations;
    res.report.residual = std::max(res.report.residual, rep.residual);
    if (res.report.status == SolveStatus::Converged || !rep) {
      res.report.status = rep.status;
      res.report.reason = rep.reason;
    }
    res.unknowns = sys.global_unknowns;
    res.floating_cells = sys.global_floating;
    res.rank_report.unknowns += sys.local_unknowns();
    return u;
  };
  const double t_start = wall_seconds();
  switch (mix) {
    case BoundaryMix::Dirichlet: res.u = solve_one(CellKind::DirichletObstacle); break;
    case BoundaryMix::Neumann: res.u = solve_one(CellKind::NeumannObstacle); break;
    case BoundaryMix::Given: res.u = solve_one(CellKind::Free); break;
    case BoundaryMix::Mixed: {
      const auto d = solve_one(CellKind::DirichletObstacle);
      const auto n = solve_one(CellKind::NeumannObstacle);
      res.u.resize(d.size());
      // eq. (9): 1 - phi = k (1 - phi_D) + (1 - k) (1 - phi_N), as hfgrid::superpose.
      for (std::size_t i = 0; i < d.size(); ++i) res.u[i] = k * d[i] + (1.0 - k) * n[i];
      break;
    }
  }
  // The wall time of the whole distributed computation, the slowest rank's (seconds).
  double mine = wall_seconds() - t_start, slowest = 0.0;
  MPI_Allreduce(&mine, &slowest, 1, MPI_DOUBLE, MPI_MAX, comm);
  res.report.seconds = slowest;
  return res;
}

std::vector<RankReport> gather_rank_reports(MPI_Comm comm, const RankReport& mine) {
  const int size = comm_size(comm), rank = comm_rank(comm);
  constexpr int kFields = 7;
  const double packed[kFields] = {static_cast<double>(mine.rank),
                                  static_cast<double>(mine.cells),
                                  static_cast<double>(mine.unknowns),
                                  mine.times.assemble_s,
                                  mine.times.setup_s,
                                  mine.times.solve_s,
                                  mine.write_s};
  std::vector<double> all(rank == 0 ? static_cast<std::size_t>(size * kFields) : 0);
  MPI_Gather(packed, kFields, MPI_DOUBLE, all.data(), kFields, MPI_DOUBLE, 0, comm);
  std::vector<RankReport> out;
  for (int r = 0; rank == 0 && r < size; ++r) {
    const double* p = &all[static_cast<std::size_t>(r * kFields)];
    RankReport rr;
    rr.rank = static_cast<int>(p[0]);
    rr.cells = static_cast<Index>(p[1]);
    rr.unknowns = static_cast<Index>(p[2]);
    rr.times = {p[3], p[4], p[5]};
    rr.write_s = p[6];
    out.push_back(rr);
  }
  return out;
}

}  // namespace hfgrid::distributed
