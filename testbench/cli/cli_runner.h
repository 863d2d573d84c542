// Runs the hfgrid binary as a user would and captures its exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "private_temp.h"

namespace hfgrid::test {

struct CliResult {
  int code = -1;
  std::string out, err;
};

/// The test process's private temporary folder (private_temp.h).
inline std::filesystem::path temp_dir() { return process_temp_dir(); }

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs a whole shell command line (e.g. an mpirun launch) with stdin closed.
inline CliResult run_command(const std::string& command) {
  const auto dir = temp_dir();
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = command + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// Runs the hfgrid binary; `args` is a shell-quoted argument string.
inline CliResult run_cli(const std::string& args) {
  return run_command(std::string(HFGRID_BIN) + " " + args);
}

inline std::string source_path(const std::string& rel) { return std::string(HFGRID_SOURCE_DIR) + "/" + rel; }

}  // namespace hfgrid::test
