// The one expectation for bad input shared by the unit tests: an InputError whose message names
// what it must (the file, the line, the option or key).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "hfgrid/core/error.h"

namespace hfgrid::test {

/// Runs `fn`, which must throw InputError whose message contains every one of `parts` (and
/// starts with `prefix`, when given: the file or option named first).
inline void expect_input_error(const std::function<void()>& fn, const std::vector<std::string>& parts,
                               const std::string& prefix = {}) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "message '" << msg << "' does not start with '" << prefix << "'";
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-InputError: " << e.what();
    return;
  }
  ADD_FAILURE() << "did not throw";
}

}  // namespace hfgrid::test
