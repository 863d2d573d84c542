#include "hfgrid/distributed/hypre_solver.h"

#include <HYPRE.h>
#include <HYPRE_krylov.h>
#include <HYPRE_parcsr_ls.h>
#include <HYPRE_struct_ls.h>
#include <HYPRE_utilities.h>

#include <climits>
#include <cmath>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

HypreMethod parse_hypre_method(const std::string& text, int dims, const std::string& what) {
  if (text == "auto") return HypreMethod::Auto;
  if (text == "boomeramg") return HypreMethod::BoomerAmg;
  if (text == "struct") {
    if (dims > 3)
      throw InputError(what + ": struct: hypre's struct interface takes 1-D to 3-D grids, this one has " +
                       std::to_string(dims) + " axes (use boomeramg)");
    return HypreMethod::Struct;
  }
  throw InputError(what + ": unknown hypre solver '" + text + "' (auto, struct, boomeramg)");
}

std::string_view to_string(HypreMethod method) {
  switch (method) {
    case HypreMethod::Auto: return "auto";
    case HypreMethod::Struct: return "hypre-struct-pfmg-pcg";
    case HypreMethod::BoomerAmg: return "hypre-ij-boomeramg-pcg";
  }
  return "?";
}

namespace {

constexpr long kDefaultMaxIter = 500;

// Every hypre return flag goes through here; the PCG solve alone may report non-convergence.
void check(HYPRE_Int flag, const char* call, bool allow_convergence_error = false) {
  if (flag == 0) return;
  if (allow_convergence_error && HYPRE_CheckError(flag, HYPRE_ERROR_CONV) &&
      !HYPRE_CheckError(flag, HYPRE_ERROR_GENERIC | HYPRE_ERROR_MEMORY | HYPRE_ERROR_ARG)) {
    HYPRE_ClearAllErrors();
    return;
  }
  char text[256] = {0};
  HYPRE_DescribeError(flag, text);
  HYPRE_ClearAllErrors();
  throw Error(std::string(call) + " failed: " + text);
}

// A move-only hypre handle destroyed by its Destroy function.
template <class T, HYPRE_Int (*Destroy)(T)>
class Handle {
 public:
  Handle() = default;
  ~Handle() {
    if (h_) Destroy(h_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  T* out() { return &h_; }
  T get() const { return h_; }

 private:
  T h_{};
};

double global_norm2(MPI_Comm comm, const std::vector<double>& local) {
  double s = 0.0, total = 0.0;
  for (double v : local) s += v * v;
  MPI_Allreduce(&s, &total, 1, MPI_DOUBLE, MPI_SUM, comm);
  return std::sqrt(total);
}

void finish_report(SolveReport& rep, HYPRE_Int flag_conv, HYPRE_Int iterations, long max_iter,
                   double true_residual, double tol) {
  rep.iterations = iterations;
  rep.residual = true_residual;
  if (!std::isfinite(true_residual)) {
    rep.status = SolveStatus::NumericalFailure;
    rep.reason = "the residual became NaN or infinite";
  } else if (flag_conv != 0 || iterations >= max_iter) {
    rep.status = SolveStatus::MaxIterations;
    rep.reason = "not converged after " + std::to_string(iterations) + " PCG iterations";
  } else if (true_residual > 100.0 * tol) {
    rep.status = SolveStatus::Stagnated;
    rep.reason =
        "PCG stopped but the recomputed residual " + std::to_string(true_residual) + " exceeds the tolerance";
  } else {
    rep.status = SolveStatus::Converged;
    rep.reason = "converged in " + std::to_string(iterations) + " PCG iterations";
  }
}

// Collective: does any rank's block hold a Neumann obstacle?
bool has_neumann(MPI_Comm comm, const LocalBlock& block) {
  int neumann = 0, any = 0;
  for (std::uint8_t c : block.codes()) neumann |= c == cell_kind_code(CellKind::NeumannObstacle);
  MPI_Allreduce(&neumann, &any, 1, MPI_INT, MPI_MAX, comm);
  return any != 0;
}

// The first periodic axis (of extent > 1) whose extent is not a power of two, or -1.
int non_power_of_two_periodic_axis(const GridShape& shape) {
  for (int a = 0; a < shape.dims(); ++a) {
    const Index e = shape.extent(a);
    if (shape.periodic(a) && e > 1 && (e & (e - 1)) != 0) return a;
  }
  return -1;
}

// ---- struct interface: PFMG-preconditioned CG on the rank's box ----
SolveReport solve_struct(MPI_Comm comm, const LocalBlock& block, const DistributedSystem& sys,
                         const SolverParams& params, long max_iter, std::vector<double>& u_own,
                         PhaseTimes& times) {
  const double t0 = wall_seconds();
  const GridShape& shape = block.shape();
  const int dims = shape.dims();
  HYPRE_Int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, periodic[3] = {0, 0, 0};
  for (int a = 0; a < dims; ++a) {
    lo[a] = static_cast<HYPRE_Int>(block.box().lo[static_cast<std::size_t>(a)]);
    hi[a] = static_cast<HYPRE_Int>(block.box().hi[static_cast<std::size_t>(a)] - 1);
    // A periodic axis of extent 1 links a cell to itself, which carries nothing: the same
    // operator as a non-periodic axis with zero coefficients.
    if (shape.periodic(a) && shape.extent(a) > 1) periodic[a] = static_cast<HYPRE_Int>(shape.extent(a));
  }
  Handle<HYPRE_StructGrid, HYPRE_StructGridDestroy> grid;
  check(HYPRE_StructGridCreate(comm, dims, grid.out()), "HYPRE_StructGridCreate");
  check(HYPRE_StructGridSetExtents(grid.get(), lo, hi), "HYPRE_StructGridSetExtents");
  check(HYPRE_StructGridSetPeriodic(grid.get(), periodic), "HYPRE_StructGridSetPeriodic");
  check(HYPRE_StructGridAssemble(grid.get()), "HYPRE_StructGridAssemble");

  const int entries = 2 * dims + 1;  // centre, then -e_a, +e_a per axis
  Handle<HYPRE_StructStencil, HYPRE_StructStencilDestroy> stencil;
  check(HYPRE_StructStencilCreate(dims, entries, stencil.out()), "HYPRE_StructStencilCreate");
  std::vector<HYPRE_Int> entry_ids(static_cast<std::size_t>(entries));
  for (int e = 0; e < entries; ++e) {
    HYPRE_Int offset[3] = {0, 0, 0};
    if (e > 0) offset[(e - 1) / 2] = (e - 1) % 2 == 0 ? -1 : 1;
    check(HYPRE_StructStencilSetElement(stencil.get(), e, offset), "HYPRE_StructStencilSetElement");
    entry_ids[static_cast<std::size_t>(e)] = e;
  }

  // Coefficients of eq. (3) per own cell (laplace_system.h); identity rows elsewhere.
  const auto& own = block.own_cells();
  const std::size_t n = own.size();
  std::vector<double> values(n * static_cast<std::size_t>(entries), 0.0), rhs(n, 0.0), x(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double* v = &values[i * static_cast<std::size_t>(entries)];
    const Index p = own[i];
    if (sys.unknown_id[static_cast<std::size_t>(p)] < 0) {
      v[0] = 1.0;
      continue;
    }
    for (int a = 0; a < dims; ++a) {
      if (shape.periodic(a) && shape.extent(a) == 1) continue;
      for (int s = 0; s < 2; ++s) {
        const Index nb = p + (s == 0 ? -1 : 1) * block.padded_stride(a);
        const std::uint8_t code = block.code(nb);
        if (code == cell_kind_code(CellKind::NeumannObstacle)) continue;  // no flux
        v[0] += 1.0;                                                      // ring, clamped or free
        if (code == cell_kind_code(CellKind::Goal)) rhs[i] += 1.0;
        if (code == cell_kind_code(CellKind::Free)) v[1 + 2 * a + s] = -1.0;
      }
    }
  }
  Handle<HYPRE_StructMatrix, HYPRE_StructMatrixDestroy> a;
  check(HYPRE_StructMatrixCreate(comm, grid.get(), stencil.get(), a.out()), "HYPRE_StructMatrixCreate");
  check(HYPRE_StructMatrixInitialize(a.get()), "HYPRE_StructMatrixInitialize");
  check(HYPRE_StructMatrixSetBoxValues(a.get(), lo, hi, entries, entry_ids.data(), values.data()),
        "HYPRE_StructMatrixSetBoxValues");
  check(HYPRE_StructMatrixAssemble(a.get()), "HYPRE_StructMatrixAssemble");
  values = {};
  Handle<HYPRE_StructVector, HYPRE_StructVectorDestroy> b, xv, r;
  for (auto* vec : {&b, &xv, &r}) {
    check(HYPRE_StructVectorCreate(comm, grid.get(), vec->out()), "HYPRE_StructVectorCreate");
    check(HYPRE_StructVectorInitialize(vec->get()), "HYPRE_StructVectorInitialize");
  }
  check(HYPRE_StructVectorSetBoxValues(b.get(), lo, hi, rhs.data()), "HYPRE_StructVectorSetBoxValues");
  check(HYPRE_StructVectorSetBoxValues(r.get(), lo, hi, rhs.data()), "HYPRE_StructVectorSetBoxValues");
  check(HYPRE_StructVectorSetBoxValues(xv.get(), lo, hi, x.data()), "HYPRE_StructVectorSetBoxValues");
  for (auto* vec : {&b, &xv, &r}) check(HYPRE_StructVectorAssemble(vec->get()), "HYPRE_StructVectorAssemble");
  const double bnorm = global_norm2(comm, rhs);
  const double t1 = wall_seconds();
  times.assemble_s += t1 - t0;

  // PFMG's interpolation divides by the stencil collapsed across the coarsening direction; a free
  // cell between Neumann walls that links only across that direction collapses to 0 and PFMG
  // breaks down (NaN). With Neumann obstacles present the preconditioner is therefore SMG, whose
  // line solves need no such division (Schaffer, "A semicoarsening multigrid method for elliptic
  // partial differential equations with highly discontinuous and anisotropic coefficients", SIAM J.
  // Sci. Comput. 20 (1998) 228-242).
  const bool any_neumann = has_neumann(comm, block);
  if (any_neumann) {
    const int axis = non_power_of_two_periodic_axis(shape);
    if (axis >= 0)
      throw InputError(
          "--mpi-solver struct: with Neumann obstacles the struct path preconditions with SMG, which "
          "needs power-of-two periodic extents; periodic axis " +
          std::to_string(axis) + " has " + std::to_string(shape.extent(axis)) +
          " cells (use boomeramg or auto)");
  }
  Handle<HYPRE_StructSolver, HYPRE_StructPCGDestroy> pcg;
  Handle<HYPRE_StructSolver, HYPRE_StructPFMGDestroy> pfmg;
  Handle<HYPRE_StructSolver, HYPRE_StructSMGDestroy> smg;
  check(HYPRE_StructPCGCreate(comm, pcg.out()), "HYPRE_StructPCGCreate");
  HYPRE_StructPCGSetMaxIter(pcg.get(), static_cast<HYPRE_Int>(max_iter));
  HYPRE_StructPCGSetTol(pcg.get(), params.tol);
  HYPRE_StructPCGSetTwoNorm(pcg.get(), 1);  // stop on ||r||_2 / ||b||_2, hfgrid's criterion
  HYPRE_StructPCGSetRelChange(pcg.get(), 0);
  HYPRE_StructPCGSetLogging(pcg.get(), 1);
  SolveReport rep;
  if (!any_neumann) {
    check(HYPRE_StructPFMGCreate(comm, pfmg.out()), "HYPRE_StructPFMGCreate");
    HYPRE_StructPFMGSetMaxIter(pfmg.get(), 1);  // one V-cycle per preconditioner application
    HYPRE_StructPFMGSetTol(pfmg.get(), 0.0);
    HYPRE_StructPFMGSetZeroGuess(pfmg.get());
    HYPRE_StructPFMGSetRelaxType(pfmg.get(),
                                 2);  // symmetric red-black Gauss-Seidel: a symmetric preconditioner
    HYPRE_StructPFMGSetNumPreRelax(pfmg.get(), 1);
    HYPRE_StructPFMGSetNumPostRelax(pfmg.get(), 1);
    HYPRE_StructPCGSetPrecond(pcg.get(), HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pfmg.get());
    rep.method = std::string(to_string(HypreMethod::Struct));
  } else {
    check(HYPRE_StructSMGCreate(comm, smg.out()), "HYPRE_StructSMGCreate");
    HYPRE_StructSMGSetMemoryUse(smg.get(), 0);
    HYPRE_StructSMGSetMaxIter(smg.get(), 1);  // one V-cycle per preconditioner application
    HYPRE_StructSMGSetTol(smg.get(), 0.0);
    HYPRE_StructSMGSetZeroGuess(smg.get());
    HYPRE_StructSMGSetNumPreRelax(smg.get(), 1);
    HYPRE_StructSMGSetNumPostRelax(smg.get(), 1);
    HYPRE_StructPCGSetPrecond(pcg.get(), HYPRE_StructSMGSolve, HYPRE_StructSMGSetup, smg.get());
    rep.method = "hypre-struct-smg-pcg";
  }
  HYPRE_Int iterations = 0, conv = 0;
  double t2 = t1;
  if (bnorm > 0.0) {
    check(HYPRE_StructPCGSetup(pcg.get(), a.get(), b.get(), xv.get()), "HYPRE_StructPCGSetup");
    t2 = wall_seconds();
    times.setup_s += t2 - t1;
    conv = HYPRE_StructPCGSolve(pcg.get(), a.get(), b.get(), xv.get());
    check(conv, "HYPRE_StructPCGSolve", true);
    HYPRE_StructPCGGetNumIterations(pcg.get(), &iterations);
  }
  check(HYPRE_StructVectorGetBoxValues(xv.get(), lo, hi, x.data()), "HYPRE_StructVectorGetBoxValues");
  check(HYPRE_StructMatrixMatvec(-1.0, a.get(), xv.get(), 1.0, r.get()), "HYPRE_StructMatrixMatvec");
  std::vector<double> res(n);
  check(HYPRE_StructVectorGetBoxValues(r.get(), lo, hi, res.data()), "HYPRE_StructVectorGetBoxValues");
  const double rnorm = global_norm2(comm, res);
  u_own.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (sys.unknown_id[static_cast<std::size_t>(own[i])] >= 0) u_own[i] = x[i];
  times.solve_s += wall_seconds() - t2;
  finish_report(rep, conv, iterations, max_iter, bnorm > 0.0 ? rnorm / bnorm : rnorm, params.tol);
  return rep;
}

// ---- IJ interface: BoomerAMG-preconditioned CG on the unknowns' rows ----
SolveReport solve_ij(MPI_Comm comm, const LocalBlock& block, const DistributedSystem& sys,
                     const SolverParams& params, long max_iter, std::vector<double>& u_own,
                     PhaseTimes& times) {
  const double t0 = wall_seconds();
  if (sys.global_unknowns > INT_MAX)
    throw InputError("grid " + block.shape().to_string() + ": " + std::to_string(sys.global_unknowns) +
                     " unknowns exceed the 2^31 rows of Debian's hypre (32-bit HYPRE_BigInt)");
  const auto m = static_cast<HYPRE_Int>(sys.local_unknowns());
  const auto ilower = static_cast<HYPRE_BigInt>(sys.first_unknown);
  const HYPRE_BigInt iupper = ilower + m - 1;  // ilower - 1 on a rank without unknowns
  std::vector<HYPRE_Int> ncols(static_cast<std::size_t>(m)), diag_sizes(static_cast<std::size_t>(m)),
      offd_sizes(static_cast<std::size_t>(m));
  std::vector<HYPRE_BigInt> rows(static_cast<std::size_t>(m)), cols;
  std::vector<double> vals, rhs(static_cast<std::size_t>(m)), x(static_cast<std::size_t>(m), 0.0);
  cols.reserve(static_cast<std::size_t>(m) * static_cast<std::size_t>(2 * block.shape().dims() + 1));
  vals.reserve(cols.capacity());
  SystemRow row;
  for (HYPRE_Int i = 0; i < m; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    system_row(block, sys, sys.cell_of_unknown[ui], row);
    rows[ui] = ilower + i;
    rhs[ui] = row.rhs;
    cols.push_back(ilower + i);
    vals.push_back(row.diag);
    diag_sizes[ui] = 1;
    for (std::size_t k = 0; k < row.cols.size(); ++k) {
      const auto j = static_cast<HYPRE_BigInt>(row.cols[k]);
      cols.push_back(j);
      vals.push_back(row.vals[k]);
      (j >= ilower && j <= iupper ? diag_sizes[ui] : offd_sizes[ui]) += 1;
    }
    ncols[ui] = static_cast<HYPRE_Int>(1 + row.cols.size());
  }
  Handle<HYPRE_IJMatrix, HYPRE_IJMatrixDestroy> a;
  check(HYPRE_IJMatrixCreate(comm, ilower, iupper, ilower, iupper, a.out()), "HYPRE_IJMatrixCreate");
  check(HYPRE_IJMatrixSetObjectType(a.get(), HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
  check(HYPRE_IJMatrixSetDiagOffdSizes(a.get(), diag_sizes.data(), offd_sizes.data()),
        "HYPRE_IJMatrixSetDiagOffdSizes");
  check(HYPRE_IJMatrixInitialize(a.get()), "HYPRE_IJMatrixInitialize");
  if (m > 0)
    check(HYPRE_IJMatrixSetValues(a.get(), m, ncols.data(), rows.data(), cols.data(), vals.data()),
          "HYPRE_IJMatrixSetValues");
  check(HYPRE_IJMatrixAssemble(a.get()), "HYPRE_IJMatrixAssemble");
  cols = {};
  vals = {};
  HYPRE_ParCSRMatrix par_a = nullptr;
  check(HYPRE_IJMatrixGetObject(a.get(), reinterpret_cast<void**>(&par_a)), "HYPRE_IJMatrixGetObject");
  Handle<HYPRE_IJVector, HYPRE_IJVectorDestroy> b, xv, r;
  for (auto* vec : {&b, &xv, &r}) {
    check(HYPRE_IJVectorCreate(comm, ilower, iupper, vec->out()), "HYPRE_IJVectorCreate");
    check(HYPRE_IJVectorSetObjectType(vec->get(), HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
    check(HYPRE_IJVectorInitialize(vec->get()), "HYPRE_IJVectorInitialize");
  }
  if (m > 0) {
    check(HYPRE_IJVectorSetValues(b.get(), m, rows.data(), rhs.data()), "HYPRE_IJVectorSetValues");
    check(HYPRE_IJVectorSetValues(r.get(), m, rows.data(), rhs.data()), "HYPRE_IJVectorSetValues");
    check(HYPRE_IJVectorSetValues(xv.get(), m, rows.data(), x.data()), "HYPRE_IJVectorSetValues");
  }
  HYPRE_ParVector par_b = nullptr, par_x = nullptr, par_r = nullptr;
  for (auto [vec, par] : {std::pair{&b, &par_b}, std::pair{&xv, &par_x}, std::pair{&r, &par_r}}) {
    check(HYPRE_IJVectorAssemble(vec->get()), "HYPRE_IJVectorAssemble");
    check(HYPRE_IJVectorGetObject(vec->get(), reinterpret_cast<void**>(par)), "HYPRE_IJVectorGetObject");
  }
  const double bnorm = global_norm2(comm, rhs);
  const double t1 = wall_seconds();
  times.assemble_s += t1 - t0;

  Handle<HYPRE_Solver, HYPRE_ParCSRPCGDestroy> pcg;
  Handle<HYPRE_Solver, HYPRE_BoomerAMGDestroy> amg;
  check(HYPRE_ParCSRPCGCreate(comm, pcg.out()), "HYPRE_ParCSRPCGCreate");
  HYPRE_PCGSetMaxIter(pcg.get(), static_cast<HYPRE_Int>(max_iter));
  HYPRE_PCGSetTol(pcg.get(), params.tol);
  HYPRE_PCGSetTwoNorm(pcg.get(), 1);  // stop on ||r||_2 / ||b||_2, hfgrid's criterion
  HYPRE_PCGSetRelChange(pcg.get(), 0);
  HYPRE_PCGSetLogging(pcg.get(), 1);
  check(HYPRE_BoomerAMGCreate(amg.out()), "HYPRE_BoomerAMGCreate");
  HYPRE_BoomerAMGSetPrintLevel(amg.get(), 0);
  HYPRE_BoomerAMGSetCoarsenType(amg.get(), 10);  // HMIS
  HYPRE_BoomerAMGSetInterpType(amg.get(), 6);    // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg.get(), 4);
  HYPRE_BoomerAMGSetStrongThreshold(amg.get(), block.shape().dims() <= 2 ? 0.25 : 0.5);
  HYPRE_BoomerAMGSetRelaxType(amg.get(), 6);  // hybrid symmetric Gauss-Seidel: a symmetric preconditioner
  HYPRE_BoomerAMGSetNumSweeps(amg.get(), 1);
  HYPRE_BoomerAMGSetMaxIter(amg.get(), 1);  // one V-cycle per preconditioner application
  HYPRE_BoomerAMGSetTol(amg.get(), 0.0);
  HYPRE_PCGSetPrecond(pcg.get(), reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                      reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), amg.get());
  SolveReport rep;
  rep.method = std::string(to_string(HypreMethod::BoomerAmg));
  HYPRE_Int iterations = 0, conv = 0;
  double t3 = t1;
  if (bnorm > 0.0) {
    check(HYPRE_ParCSRPCGSetup(pcg.get(), par_a, par_b, par_x), "HYPRE_ParCSRPCGSetup");
    t3 = wall_seconds();
    times.setup_s += t3 - t1;
    conv = HYPRE_ParCSRPCGSolve(pcg.get(), par_a, par_b, par_x);
    check(conv, "HYPRE_ParCSRPCGSolve", true);
    HYPRE_PCGGetNumIterations(pcg.get(), &iterations);
  }
  check(HYPRE_ParCSRMatrixMatvec(-1.0, par_a, par_x, 1.0, par_r), "HYPRE_ParCSRMatrixMatvec");
  std::vector<double> res(static_cast<std::size_t>(m));
  if (m > 0) {
    check(HYPRE_IJVectorGetValues(xv.get(), m, rows.data(), x.data()), "HYPRE_IJVectorGetValues");
    check(HYPRE_IJVectorGetValues(r.get(), m, rows.data(), res.data()), "HYPRE_IJVectorGetValues");
  }
  const double rnorm = global_norm2(comm, res);
  times.solve_s += wall_seconds() - t3;
  // Scatter the unknowns onto the own box (box order).
  u_own.assign(block.own_cells().size(), 0.0);
  std::size_t next = 0;
  for (std::size_t i = 0; i < block.own_cells().size() && next < sys.cell_of_unknown.size(); ++i)
    if (block.own_cells()[i] == sys.cell_of_unknown[next]) u_own[i] = x[next++];
  finish_report(rep, conv, iterations, max_iter, bnorm > 0.0 ? rnorm / bnorm : rnorm, params.tol);
  return rep;
}

}  // namespace

SolveReport solve_hypre(MPI_Comm comm, const LocalBlock& block, const DistributedSystem& sys,
                        HypreMethod method, const SolverParams& params, std::vector<double>& u_own,
                        PhaseTimes& times) {
  if (!(params.tol > 0.0)) throw InputError("--tol: must be positive, got " + std::to_string(params.tol));
  if (params.max_iter < 0 || params.max_iter > INT_MAX)
    throw InputError("--max-iter: must be in [0, 2^31), got " + std::to_string(params.max_iter));
  const long max_iter = params.max_iter > 0 ? params.max_iter : kDefaultMaxIter;
  if (method == HypreMethod::Auto) {
    const GridShape& shape = block.shape();
    const bool neumann = has_neumann(comm, block);
    // PFMG where it applies; with Neumann obstacles BoomerAMG, which needed 9 PCG iterations
    // against SMG's 57 on the Neumann Berlin_1_256 street map (docs/scale-out.md).
    method = shape.dims() <= 3 && !neumann ? HypreMethod::Struct : HypreMethod::BoomerAmg;
  }
  if (method == HypreMethod::Struct) {
    if (block.shape().dims() > 3) parse_hypre_method("struct", block.shape().dims());  // throws
    return solve_struct(comm, block, sys, params, max_iter, u_own, times);
  }
  return solve_ij(comm, block, sys, params, max_iter, u_own, times);
}

}  // namespace hfgrid::distributed
