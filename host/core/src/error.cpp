#include "hfgrid/core/error.h"

namespace hfgrid {

std::string where(const std::string& file, long line, const std::string& what) {
  std::string out;
  out.reserve(file.size() + what.size() + 24);
  out.append(file);
  if (line > 0) out.append(":").append(std::to_string(line));
  if (!out.empty()) out.append(": ");
  out.append(what);
  return out;
}

}  // namespace hfgrid
