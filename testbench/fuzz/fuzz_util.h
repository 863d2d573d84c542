// Shared pieces of the fuzz targets (docs/fuzzing.md): the process's private temporary folder,
// writing an input into it, and the failure report.
//
// A target's contract: it returns 0 for every input. An input the parser refuses with
// hfgrid::InputError is an expected outcome; a crash, a sanitizer report, another exception, a
// hang, a blown memory limit or a failed check() is a bug (libFuzzer saves the input). The
// parsers run with the CLI's default input limits (input_limits.h), so that -malloc_limit_mb
// catches a reader that allocates what a header announces before checking it against the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace hfgrid::fuzz {

/// The process's private folder (testbench/support/private_temp.h): made on first use with
/// mkdtemp(3) under $TMPDIR (default /tmp), so no fixed name in a shared folder is ever used, and
/// removed with everything in it when the process exits normally (libFuzzer's exit after -runs
/// or -max_total_time too; not after a crash, whose input libFuzzer has saved).
const std::string& temp_dir();
/// temp_dir() / name.
std::string temp_path(std::string_view name);
/// Writes the bytes to temp_path(name), replacing the file; returns its path. A failure to
/// write is the harness's problem, not the parser's: it aborts with a message.
std::string write_input(std::string_view name, const std::uint8_t* data, std::size_t size);
std::string write_input(std::string_view name, std::string_view bytes);
/// Removes temp_path(name) if it exists (so nothing of the previous input is seen by the next).
void remove_input(std::string_view name);
/// The whole file (for checks of what a function left on disk); aborts when unreadable.
std::string read_back(const std::string& path);

/// The largest result (cells or pixels) a target also writes back and reads again: a 64-KiB PNG
/// may hold 2^26 pixels (deflate's 1032:1), whose round trip alone would take seconds under ASan.
inline constexpr std::int64_t kRoundTripMaxCells = std::int64_t{1} << 20;

/// Reports a broken promise of the code under test (what its header documents) and aborts, so
/// that libFuzzer saves the input as a crash and the replay test fails.
[[noreturn]] void fail(const std::string& what);
/// fail(what) unless `ok`. `what` is only formatted by the caller when it needs to be: pass a
/// literal, or test first and call fail() with a formatted message.
inline void check(bool ok, const char* what) {
  if (!ok) fail(what);
}

}  // namespace hfgrid::fuzz
