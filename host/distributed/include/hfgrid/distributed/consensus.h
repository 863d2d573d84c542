// Errors agreed by every rank. An exception on one rank while the others enter a collective call
// would hang them, so every step that can fail locally (loading a map, checking memory,
// assembling) runs inside collectively(): it catches the exception, all ranks learn by an
// allreduce whether any rank failed, and then every rank throws the same exception, carrying the
// message of the lowest failing rank ("rank R: ..."). The CLI prints it on rank 0 only.
#pragma once

#include <mpi.h>
#include <exception>
#include <utility>

namespace hfgrid::distributed {

/// Collective: if `local_error` is set on any rank of `comm`, throws on every rank: an
/// InputError for bad input or lack of memory (std::bad_alloc), an hfgrid::Error otherwise.
void agree(MPI_Comm comm, const std::exception_ptr& local_error);

/// Collective: runs `work` on every rank and agrees on its failure (see agree()).
template <class F>
void collectively(MPI_Comm comm, F&& work) {
  std::exception_ptr error;
  try {
    std::forward<F>(work)();
  } catch (...) {
    error = std::current_exception();
  }
  agree(comm, error);
}

}  // namespace hfgrid::distributed
