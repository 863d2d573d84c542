#include "hfgrid/distributed/consensus.h"

#include <new>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

namespace {

enum ErrorClass : int { kNone = 0, kInput = 1, kOther = 2 };

ErrorClass classify(const std::exception_ptr& error, std::string& message) {
  if (!error) return kNone;
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    message = e.what();
    return kInput;
  } catch (const std::bad_alloc&) {
    message = "out of memory (the grid is too large for this rank's memory; use more ranks)";
    return kInput;
  } catch (const std::exception& e) {
    message = e.what();
    return kOther;
  } catch (...) {
    message = "unknown error";
    return kOther;
  }
}

}  // namespace

void agree(MPI_Comm comm, const std::exception_ptr& local_error) {
  std::string message;
  const ErrorClass mine = classify(local_error, message);
  const int rank = comm_rank(comm), size = comm_size(comm);
  // The lowest failing rank speaks for all.
  int candidate = mine == kNone ? size : rank;
  int first = size;
  MPI_Allreduce(&candidate, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return;
  int header[2] = {static_cast<int>(mine), static_cast<int>(message.size())};
  MPI_Bcast(header, 2, MPI_INT, first, comm);
  message.resize(static_cast<std::size_t>(header[1]));
  MPI_Bcast(message.data(), header[1], MPI_CHAR, first, comm);
  const std::string text = size > 1 ? "rank " + std::to_string(first) + ": " + message : message;
  if (header[0] == kInput) throw InputError(text);
  throw Error(text);
}

}  // namespace hfgrid::distributed
