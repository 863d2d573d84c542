#include "hfgrid/core/input_limits.h"

#include "hfgrid/core/error.h"
#include "io_util.h"

namespace hfgrid {

namespace {
InputLimits& process_limits() {
  static InputLimits limits;
  return limits;
}
}  // namespace

std::uint64_t InputLimits::max_raster_file_bytes() const {
  constexpr std::uint64_t kHeaderBytes = std::uint64_t{1} << 20;
  return 8 * static_cast<std::uint64_t>(max_cells) + kHeaderBytes;
}

const InputLimits& default_input_limits() { return process_limits(); }

void set_default_input_limits(const InputLimits& limits) {
  if (limits.max_cells < 1 || limits.max_cells > GridShape::kMaxCells)
    throw InputError("max cells " + std::to_string(limits.max_cells) + " is outside 1.." +
                     std::to_string(GridShape::kMaxCells));
  if (limits.max_text_bytes == 0) throw InputError("max text bytes must be positive");
  process_limits() = limits;
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes) {
  return io::read_file(path, max_bytes);
}

std::string read_input_fd(int fd, const std::string& path, std::uint64_t max_bytes) {
  return io::read_fd(fd, path, max_bytes);
}

void check_cell_limit(const std::string& path, long line, const std::vector<Index>& extents,
                      const InputLimits& limits) {
  // The product saturates at 2^63 instead of overflowing (it is only compared and printed).
  constexpr std::uint64_t kCap = std::uint64_t{1} << 63;
  std::uint64_t cells = 1;
  std::string dims;
  for (Index e : extents) {
    dims += (dims.empty() ? "" : " x ") + std::to_string(e);
    if (e <= 0 || cells > kCap) continue;
    const auto extent = static_cast<std::uint64_t>(e);
    cells = cells > kCap / extent ? kCap + 1 : cells * extent;
  }
  if (cells <= static_cast<std::uint64_t>(limits.max_cells)) return;
  const std::string product = cells > kCap ? " (more than 2^63)" : " = " + std::to_string(cells);
  throw InputError(where(path, line,
                         dims + product + " cells is more than the limit of " +
                             std::to_string(limits.max_cells) + " cells (raise it with --max-cells)"));
}

}  // namespace hfgrid
