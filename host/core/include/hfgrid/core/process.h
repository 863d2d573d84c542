// Child processes without a shell: an argument vector goes to posix_spawn(3) as it is, so no
// text of a config, map name or path is ever parsed as a command (the shell's quoting and
// expansion rules, POSIX.1-2017 XCU §2.6, never apply).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace hfgrid {

struct ProcessOptions {
  bool search_path = false;      ///< look argv[0] up in PATH (posix_spawnp) instead of taking it as a path
  std::string working_dir;       ///< the child's folder; empty: this process's
  std::vector<std::string> env;  ///< "NAME=value" entries that replace or add to this process's environment
  /// Where the child's stdout and stderr go: this process's stderr (false), or captured into
  /// ProcessResult::output (true), of which the last `max_output_bytes` are kept.
  bool capture_output = false;
  std::size_t max_output_bytes = std::size_t{1} << 20;
  /// When set (and not capturing), the child's stdout and stderr go to this file, created or
  /// replaced (mode 0600).
  std::optional<std::string> output_file;
};

struct ProcessResult {
  int exit_code = -1;  ///< the exit status, when the child exited
  int signal = 0;      ///< the signal that killed it, or 0
  std::string output;  ///< the captured stdout + stderr (the last max_output_bytes)
  bool ok() const { return signal == 0 && exit_code == 0; }
  /// "exit status N" or "killed by signal N".
  std::string describe() const;
};

/// Starts argv[0] with the arguments argv[1..] and waits for it (EINTR-safe). Error (not
/// InputError) when it cannot be started, naming the program and the reason; the child's own
/// failure is a result, not an exception.
ProcessResult run_process(const std::vector<std::string>& argv, const ProcessOptions& options = {});

}  // namespace hfgrid
