// CHOLMOD and CAMD, loaded when first used rather than when hfgrid's libraries load.
//
// Loading CHOLMOD brings in OpenBLAS, LAPACK, libgfortran and METIS: about 5.5 ms of a process's
// start on the build VM, and OpenBLAS starts its thread pool as it loads (docs/performance.md,
// "Whole process"). Most commands never factor a matrix (multigrid, the relaxations, the map
// tools, the wide field by layers), so hfgrid resolves the few entry points it calls from the
// libraries at the first call, and a process that does not factor never loads them. Multigrid
// factors only where its coarsening stops on a level of more than 512 active cells (mazes, walls
// without flux: multigrid_parts.h, CoarsestSolve). OpenBLAS is
// loaded first and into the global scope, so CHOLMOD's BLAS calls resolve to it whatever BLAS
// the system's alternatives name (supernodal CHOLMOD is about 2x faster with it;
// cmake/FindSuiteSparse.cmake).
//
// This header needs the SuiteSparse headers on the include path (-I/usr/include/suitesparse).
#pragma once

#include <camd.h>
#include <cholmod.h>

#include <Eigen/SparseCore>
#include <cstddef>
#include <type_traits>

namespace hfgrid::suitesparse {

/// The entry points hfgrid calls, typed by their declarations in cholmod.h and camd.h (SuiteSparse
/// 5.12 user guides: CHOLMOD, "Core and Cholesky modules"; CAMD, "camd_order").
struct Library {
  decltype(&::cholmod_start) start;
  decltype(&::cholmod_finish) finish;
  decltype(&::cholmod_analyze_p) analyze_p;
  decltype(&::cholmod_factorize) factorize;
  decltype(&::cholmod_copy_factor) copy_factor;
  decltype(&::cholmod_free_factor) free_factor;
  decltype(&::cholmod_solve2) solve2;
  decltype(&::cholmod_free_dense) free_dense;
  decltype(&::cholmod_l_start) l_start;
  decltype(&::cholmod_l_finish) l_finish;
  decltype(&::cholmod_l_analyze) l_analyze;
  decltype(&::cholmod_l_factorize) l_factorize;
  decltype(&::cholmod_l_solve) l_solve;
  decltype(&::cholmod_l_free_dense) l_free_dense;
  decltype(&::cholmod_l_free_factor) l_free_factor;
  decltype(&::camd_defaults) camd_defaults;
  decltype(&::camd_order) camd_order;
};

/// The libraries, loaded at the first call (once, safely from several threads). Throws
/// hfgrid::Error naming the library and the dynamic loader's message when one cannot be loaded
/// or lacks an entry point.
const Library& library();

/// CHOLMOD's workspace and one factor, released together (cholmod_free_factor, then
/// cholmod_finish: the factor's memory is counted in the workspace), for the int (cholmod_*) or
/// the long (cholmod_l_*) interface. Constructing one loads the libraries (library()).
template <class Index>
struct Session {
  static_assert(std::is_same_v<Index, int> || std::is_same_v<Index, SuiteSparse_long>);
  static constexpr bool kLong = std::is_same_v<Index, SuiteSparse_long>;

  const Library& lib = library();
  cholmod_common common{};
  cholmod_factor* factor = nullptr;

  /// Quiet: CHOLMOD prints nothing (by default it prints its warnings, "not positive definite"
  /// among them, to standard output); a failure is reported by the status the callers check.
  Session() {
    if constexpr (kLong)
      lib.l_start(&common);
    else
      lib.start(&common);
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Session() {
    release_factor();
    if constexpr (kLong)
      lib.l_finish(&common);
    else
      lib.finish(&common);
  }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Frees the factor, if there is one; the workspace stays.
  void release_factor() {
    if (factor == nullptr) return;
    if constexpr (kLong)
      lib.l_free_factor(&factor, &common);
    else
      lib.free_factor(&factor, &common);
  }
};

/// A non-owning CHOLMOD view of a compressed symmetric matrix whose both triangles are stored
/// (CHOLMOD reads the lower one), for the int (cholmod_*) or long (cholmod_l_*) interface.
template <class Index>
cholmod_sparse symmetric_view(Eigen::SparseMatrix<double, Eigen::ColMajor, Index>& a) {
  static_assert(std::is_same_v<Index, int> || std::is_same_v<Index, SuiteSparse_long>);
  cholmod_sparse v{};
  v.nrow = v.ncol = static_cast<std::size_t>(a.rows());
  v.nzmax = static_cast<std::size_t>(a.nonZeros());
  v.p = a.outerIndexPtr();
  v.i = a.innerIndexPtr();
  v.x = a.valuePtr();
  v.stype = -1;
  v.itype = std::is_same_v<Index, int> ? CHOLMOD_INT : CHOLMOD_LONG;
  v.xtype = CHOLMOD_REAL;
  v.dtype = CHOLMOD_DOUBLE;
  v.sorted = 1;
  v.packed = 1;
  return v;
}

}  // namespace hfgrid::suitesparse
