#include "hfgrid/distributed/parallel_npy.h"

#include <bit>
#include <climits>

#include "hfgrid/core/error.h"
#include "hfgrid/distributed/consensus.h"
#include "hfgrid/distributed/mpi_session.h"

namespace hfgrid::distributed {

static_assert(std::endian::native == std::endian::little,
              "the parallel .npy writer stores MPI's native doubles and declares them '<f8'");

std::string npy_float64_preamble(const GridShape& shape) {
  // numpy.lib.format version 1.0: magic, version, little-endian header length, then the dict
  // literal padded with spaces and a '\n' so the data starts at a multiple of 64 bytes. The same
  // bytes as hfgrid::write_npy_field (npy.cpp).
  std::string tuple = "(";
  for (int a = shape.dims() - 1; a >= 0; --a) {
    tuple += std::to_string(shape.extent(a));
    if (a > 0 || shape.dims() == 1) tuple += ",";
    if (a > 0) tuple += " ";
  }
  tuple += ")";
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': " + tuple + ", }";
  const std::string magic = "\x93NUMPY";
  const std::size_t unpadded = magic.size() + 4 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string out = magic;
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(dict.size() & 0xff);
  out += static_cast<char>(dict.size() >> 8);
  return out + dict;
}

namespace {

std::string mpi_error_text(int code) {
  char text[MPI_MAX_ERROR_STRING] = {0};
  int len = 0;
  MPI_Error_string(code, text, &len);
  return std::string(text, static_cast<std::size_t>(len));
}

// An MPI subarray type of the box inside the grid, in C order (the npy axis order: slowest first).
MPI_Datatype box_type(const BlockPartition& partition, const Box& box) {
  const int dims = partition.shape().dims();
  std::vector<int> sizes(static_cast<std::size_t>(dims)), subsizes(sizes), starts(sizes);
  for (int i = 0; i < dims; ++i) {
    const int a = dims - 1 - i;
    sizes[static_cast<std::size_t>(i)] = static_cast<int>(partition.shape().extent(a));
    subsizes[static_cast<std::size_t>(i)] = static_cast<int>(box.extent(a));
    starts[static_cast<std::size_t>(i)] = static_cast<int>(box.lo[static_cast<std::size_t>(a)]);
  }
  MPI_Datatype type;
  MPI_Type_create_subarray(dims, sizes.data(), subsizes.data(), starts.data(), MPI_ORDER_C, MPI_DOUBLE,
                           &type);
  MPI_Type_commit(&type);
  return type;
}

}  // namespace

void write_npy_field_parallel(MPI_Comm comm, const std::string& path, const BlockPartition& partition,
                              std::span<const double> own_values) {
  const int rank = comm_rank(comm);
  const Box box = partition.box(rank);
  if (static_cast<Index>(own_values.size()) != box.size())
    throw Error("write_npy_field_parallel: wrong block size");
  for (int a = 0; a < partition.shape().dims(); ++a)
    if (partition.shape().extent(a) > INT_MAX)
      throw InputError(where(path, 0, "an axis longer than 2^31 cells cannot be written with MPI-IO"));
  const std::string preamble = npy_float64_preamble(partition.shape());
  MPI_File file;
  const int open_rc =
      MPI_File_open(comm, path.c_str(), MPI_MODE_WRONLY | MPI_MODE_CREATE, MPI_INFO_NULL, &file);
  int opened = open_rc == MPI_SUCCESS, all_opened = 0;
  MPI_Allreduce(&opened, &all_opened, 1, MPI_INT, MPI_MIN, comm);
  if (!all_opened && opened) MPI_File_close(&file);
  collectively(comm, [&] {
    if (open_rc != MPI_SUCCESS)
      throw InputError(where(path, 0, "cannot open for writing: " + mpi_error_text(open_rc)));
  });
  const auto bytes =
      static_cast<MPI_Offset>(preamble.size()) + static_cast<MPI_Offset>(partition.shape().size()) * 8;
  int rc = MPI_File_set_size(file, bytes);  // also truncates an older, longer file
  if (rc == MPI_SUCCESS && rank == 0)
    rc = MPI_File_write_at(file, 0, preamble.data(), static_cast<int>(preamble.size()), MPI_CHAR,
                           MPI_STATUS_IGNORE);
  MPI_Datatype type = box_type(partition, box);
  int view_rc = MPI_File_set_view(file, static_cast<MPI_Offset>(preamble.size()), MPI_DOUBLE, type, "native",
                                  MPI_INFO_NULL);
  const int write_rc = MPI_File_write_all(file, own_values.data(), static_cast<int>(own_values.size()),
                                          MPI_DOUBLE, MPI_STATUS_IGNORE);
  const int close_rc = MPI_File_close(&file);
  MPI_Type_free(&type);
  collectively(comm, [&] {
    for (int code : {rc, view_rc, write_rc, close_rc})
      if (code != MPI_SUCCESS) throw InputError(where(path, 0, "write failed: " + mpi_error_text(code)));
  });
}

std::vector<double> gather_field(MPI_Comm comm, const BlockPartition& partition,
                                 std::span<const double> own_values, int root) {
  const int size = comm_size(comm), rank = comm_rank(comm);
  collectively(comm, [&] {
    if (partition.shape().size() > INT_MAX)
      throw InputError("grid " + partition.shape().to_string() +
                       ": too large to gather on one rank (2^31 cells)");
  });
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size), 0);
  for (int r = 0; r < size; ++r)
    counts[static_cast<std::size_t>(r)] = static_cast<int>(partition.box(r).size());
  for (std::size_t i = 1; i < counts.size(); ++i) displs[i] = displs[i - 1] + counts[i - 1];
  std::vector<double> blocks(rank == root ? static_cast<std::size_t>(partition.shape().size()) : 0);
  MPI_Gatherv(own_values.data(), static_cast<int>(own_values.size()), MPI_DOUBLE, blocks.data(),
              counts.data(), displs.data(), MPI_DOUBLE, root, comm);
  if (rank != root) return {};
  // Place each rank's block (box order) at its cells.
  const GridShape& shape = partition.shape();
  std::vector<double> field(blocks.size());
  for (int r = 0; r < size; ++r) {
    const Box box = partition.box(r);
    Coord g = box.lo;
    for (Index i = 0; i < box.size(); ++i) {
      field[static_cast<std::size_t>(shape.index(g))] =
          blocks[static_cast<std::size_t>(displs[static_cast<std::size_t>(r)] + i)];
      for (int a = 0; a < shape.dims(); ++a) {
        const auto ua = static_cast<std::size_t>(a);
        if (++g[ua] < box.hi[ua]) break;
        g[ua] = box.lo[ua];
      }
    }
  }
  return field;
}

}  // namespace hfgrid::distributed
