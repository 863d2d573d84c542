// Counts failed checks and says which: the scoreboard bookkeeping of the SystemC testbenches (the
// rtl chip's scenarios and the co-simulation's). No SystemC here.
#pragma once

#include <iostream>
#include <string>
#include <utility>

namespace hfgrid::tb {

class Checker {
 public:
  bool operator()(bool ok, const std::string& what) {
    ++checks_;
    if (!ok) {
      ++failures_;
      if (failures_ <= 50) {
        std::cerr << "FAIL ";
        if (!scope_.empty()) std::cerr << "[" << scope_ << "] ";
        std::cerr << what << "\n";
      }
    }
    return ok;
  }
  /// Names the scenario in the failure lines that follow.
  void set_scope(std::string scope) { scope_ = std::move(scope); }
  unsigned failures() const { return failures_; }
  unsigned checks() const { return checks_; }
  /// Prints the count line and returns the scenario's exit code (0: every check passed).
  int finish() const {
    std::cout << checks_ << " checks, " << failures_ << " failed\n";
    return failures_ == 0 ? 0 : 1;
  }

 private:
  std::string scope_;
  unsigned failures_ = 0, checks_ = 0;
};

}  // namespace hfgrid::tb
