// Field I/O of a block-distributed field: one float64 `.npy` (format 1.0, the same preamble as
// hfgrid::write_npy_field) written by all ranks at once with MPI-IO, each rank its own block
// through an MPI subarray file view; and the gather of a field onto one rank.
#pragma once

#include <mpi.h>
#include <span>
#include <string>
#include <vector>

#include "hfgrid/distributed/block_partition.h"

namespace hfgrid::distributed {

/// The `.npy` version 1.0 preamble of a float64 array over `shape` (npy shape = extents reversed),
/// padded so the data starts at a multiple of 64 bytes.
std::string npy_float64_preamble(const GridShape& shape);

/// Collective: writes the field whose values on this rank's box (box order) are `own_values`.
/// An unwritable file is an InputError on every rank.
void write_npy_field_parallel(MPI_Comm comm, const std::string& path, const BlockPartition& partition,
                              std::span<const double> own_values);

/// Collective: the whole field on rank `root` (cell order), empty on the other ranks. An
/// InputError when the grid is too large for one MPI message (2^31 values).
std::vector<double> gather_field(MPI_Comm comm, const BlockPartition& partition,
                                 std::span<const double> own_values, int root = 0);

}  // namespace hfgrid::distributed
