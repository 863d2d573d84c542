// The sweep's CSV: one row per run, written (one write(2) of the whole line) as the run
// finishes, so a killed sweep loses at most the line being written; synced to the disk (fsync)
// when the driver asks (at the end of every run group) and when closed; resumable.
//
// Opening takes the file's lock first (flock, exclusive: one sweep per CSV). Resume: an existing
// file is checked whole (its header, every complete row, the partial last line) before anything
// in it changes, so a file that is not a CSV of this sweep is refused and left byte for byte as
// it was; then a partially written last line (no trailing newline: the process died mid-write)
// is cut, and the run keys (column run_key) already present are returned; the driver skips those
// runs. A CSV of the version before the `adc` column is migrated (the column inserted as
// "ideal"; its run keys are unchanged). Columns and limits: docs/sweeps.md.
#pragma once

#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "hfgrid/sweep/sweep_config.h"
#include "hfgrid/sweep/sweep_run.h"

namespace hfgrid::sweep {

/// The CSV's columns, in order. run_key is the first; wall_s is the only timing column.
const std::vector<std::string>& csv_columns();
/// The fields of one row (same order as csv_columns()).
std::vector<std::string> csv_row(const RunSpec& run, const SweepSettings& settings, const RunResult& result);
/// RFC 4180 quoting where needed (a comma, quote or newline), joined with commas, newline-terminated.
std::string csv_line(const std::vector<std::string>& fields);
/// Parses one RFC 4180 line (without its newline) into fields.
std::vector<std::string> csv_split(const std::string& line);

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Column index by name; throws InputError naming the file when missing.
  std::size_t column(const std::string& name) const;
  std::string path;
};
/// Reads a sweep CSV (complete lines only). Throws InputError naming the file and line.
CsvTable read_csv(const std::string& path);

class CsvSink {
 public:
  /// Locks and opens (creating, or resuming) `path`. `truncated_bytes` receives the bytes of a
  /// partial last line that were cut. Throws InputError, the file untouched, when another sweep
  /// holds its lock, the header differs from csv_columns() (and from the legacy one), a complete
  /// line has the wrong number of fields, or the partial last line cannot be the start of a row.
  explicit CsvSink(const std::string& path, std::size_t* truncated_bytes = nullptr);
  ~CsvSink();
  CsvSink(const CsvSink&) = delete;
  CsvSink& operator=(const CsvSink&) = delete;

  /// Whether the file was written before the `adc` column existed and was migrated (the column
  /// inserted, "ideal" in every row) when opened.
  bool migrated() const { return migrated_; }
  /// The run keys present (read it before any thread appends).
  const std::set<std::string>& done() const { return done_; }
  /// Whether a row with this run key is present; thread-safe.
  bool has(const std::string& key);
  /// Appends one row with a single write(2); thread-safe.
  void append(const std::vector<std::string>& fields);
  /// Syncs the rows written so far to the disk (fsync); thread-safe. Throws Error when it fails.
  void sync();

 private:
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::set<std::string> done_;
  bool migrated_ = false;
};

}  // namespace hfgrid::sweep
