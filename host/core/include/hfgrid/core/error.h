// hfgrid's exceptions. Exceptions are for misuse and bad input at the boundary; results of
// computations (converged or not, reachable or not) are values (see solver.h).
#pragma once

#include <stdexcept>
#include <string>

namespace hfgrid {

/// Base of hfgrid's exceptions.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a file, field, option or argument that cannot be used. The message names the
/// file and line, or the field, that is wrong. The CLI maps it to exit code 2.
class InputError : public Error {
 public:
  using Error::Error;
};

/// Builds "FILE:LINE: what" (LINE omitted when 0), the form every input error takes.
std::string where(const std::string& file, long line, const std::string& what);

}  // namespace hfgrid
