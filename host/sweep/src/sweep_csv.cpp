// The sweep's resumable CSV (see sweep_csv.h).
#include "hfgrid/sweep/sweep_csv.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"

namespace hfgrid::sweep {

namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string integer(Index x) { return std::to_string(x); }

/// Columns added to the CSV after its first version, oldest first, with the value every row
/// written before them gets: `adc` (the ideal quantiser was the only path), then
/// `clamp_topology` (the node topology was the only one), then `complete`, `rounds` and
/// `chip_time_s` (single settles: no rounds, no protocol time), then `adcs` (one converter).
struct AddedColumn {
  const char* name;
  const char* fill;
};
constexpr AddedColumn kAddedColumns[] = {{"adc", "ideal"}, {"clamp_topology", "node"}, {"complete", "0"},
                                         {"rounds", ""},   {"chip_time_s", ""},        {"adcs", "1"}};
constexpr std::size_t kVersions = std::size(kAddedColumns) + 1;

/// The columns of CSV version v (0: before any added column; kVersions - 1: this version).
std::vector<std::string> version_columns(std::size_t v) {
  std::vector<std::string> cols = csv_columns();
  for (std::size_t i = v; i < std::size(kAddedColumns); ++i)
    cols.erase(std::find(cols.begin(), cols.end(), kAddedColumns[i].name));
  return cols;
}

/// What an existing file holds, checked whole before anything in it changes.
struct Existing {
  std::size_t complete = 0;             ///< bytes of complete lines; a partial last line follows them
  std::size_t version = kVersions - 1;  ///< below kVersions - 1: written before some columns existed
  std::set<std::string> keys;
};

/// Checks `content` (the file at `path`, not empty) as a sweep CSV: the header of this version
/// or an earlier one, every complete row with the header's number of fields, and a partial last
/// line that can be the start of a row (at most that many fields) or, alone in the file, the
/// start of the header. Throws InputError otherwise; the file is not touched.
Existing check_existing(const std::string& content, const std::string& path) {
  const auto refuse = [&](long line, const std::string& what) {
    throw InputError(where(path, line, what + "; the file is left as it is (use another --out)"));
  };
  const std::string header = csv_line(csv_columns());
  Existing e;
  const std::size_t last_nl = content.rfind('\n');
  e.complete = last_nl == std::string::npos ? 0 : last_nl + 1;
  if (e.complete == 0) {
    // One partial line: a header cut inside its write, or some other file.
    if (header.compare(0, content.size(), content) != 0)
      refuse(1, "one line without a final newline that is not the start of a sweep CSV header");
    return e;
  }
  const std::size_t header_end = content.find('\n') + 1;
  const std::string first = content.substr(0, header_end);
  bool known = false;
  for (std::size_t v = 0; v < kVersions && !known; ++v)
    if (first == csv_line(version_columns(v))) {
      e.version = v;
      known = true;
    }
  if (!known) refuse(1, "not a sweep CSV of this version (its header differs)");
  const std::size_t ncol = version_columns(e.version).size();
  long lineno = 1;
  for (std::size_t pos = header_end; pos < e.complete;) {
    const std::size_t end = content.find('\n', pos);
    const auto f = csv_split(content.substr(pos, end - pos));
    ++lineno;
    if (f.size() != ncol)
      refuse(lineno, std::to_string(f.size()) + " fields, expected " + std::to_string(ncol));
    e.keys.insert(f[0]);
    pos = end + 1;
  }
  if (e.complete < content.size()) {
    const auto f = csv_split(content.substr(e.complete));
    if (f.size() > ncol)
      refuse(lineno + 1, "a partial last line of " + std::to_string(f.size()) +
                             " fields, more than a row has (" + std::to_string(ncol) + ")");
  }
  return e;
}

/// The complete lines of a CSV of version `version` in this version's columns: each column it
/// lacks gets its AddedColumn fill in every row (its columns are a subsequence of this version's).
std::string migrated_content(const std::string& complete, std::size_t version) {
  const std::vector<std::string> cols = csv_columns();
  std::vector<const char*> fill(cols.size(), nullptr);
  for (std::size_t i = version; i < std::size(kAddedColumns); ++i)
    fill[static_cast<std::size_t>(std::find(cols.begin(), cols.end(), kAddedColumns[i].name) -
                                  cols.begin())] = kAddedColumns[i].fill;
  std::istringstream lines(complete);
  std::string line, out = csv_line(cols);
  std::getline(lines, line);  // the old header
  while (std::getline(lines, line)) {
    const auto old = csv_split(line);
    std::vector<std::string> f;
    f.reserve(cols.size());
    std::size_t j = 0;
    for (std::size_t i = 0; i < cols.size(); ++i) f.push_back(fill[i] ? std::string(fill[i]) : old[j++]);
    out += csv_line(f);
  }
  return out;
}

/// Writes all of `data` at the end of `fd` (O_APPEND), finishing short writes.
void write_all(int fd, const std::string& data, const std::string& path, const char* what) {
  std::size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(path + ": cannot write " + what + ": " + std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
}

/// The CSV's bytes, at most the text limit of input_limits.h (256 MiB by default, some 800,000
/// rows; --max-text-bytes raises it, docs/sweeps.md "Bad input and limits").
std::string read_all(int fd, const std::string& path) {
  return read_input_fd(fd, path, default_input_limits().max_text_bytes);
}

void sync_fd(int fd, const std::string& path) {
  if (::fsync(fd) != 0) throw Error(path + ": cannot sync the CSV to the disk: " + std::strerror(errno));
}

/// Syncs the folder of `path`, so that a file created or renamed there survives a power cut.
void sync_folder(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rows are synced; only the entry's durability is at stake
  ::fsync(fd);
  ::close(fd);
}

/// Opens `path` for appending (created when missing) and takes its lock: flock(2), exclusive,
/// advisory, held by the open file until it is closed (also when the process dies). Another
/// sweep holding it is an InputError. Retries when the name was renamed onto another file
/// between the open and the lock (a migration by another sweep), so the lock is always the
/// lock of the file the name now denotes.
int open_locked(const std::string& path) {
  for (int attempt = 0; attempt < 8; ++attempt) {
    // O_NONBLOCK: a FIFO or device named as --out must not block the open; it is refused below.
    const int fd =
        ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC | O_NONBLOCK | O_NOCTTY, 0644);
    if (fd < 0)
      throw InputError(where(path, 0, std::string("cannot open for writing: ") + std::strerror(errno)));
    struct stat kind {};
    if (::fstat(fd, &kind) != 0 || !S_ISREG(kind.st_mode)) {
      ::close(fd);
      throw InputError(where(path, 0, "is not a regular file: --out must name a CSV file"));
    }
    // Back to blocking writes: O_NONBLOCK has no effect on a regular file, cleared for clarity.
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    int rc = 0;
    do {
      rc = ::flock(fd, LOCK_EX | LOCK_NB);
    } while (rc != 0 && errno == EINTR);
    if (rc != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw InputError(where(path, 0,
                               "the CSV is in use by another sweep (it holds the file's lock); wait for it "
                               "to end or use another --out"));
      throw InputError(where(path, 0, std::string("cannot lock the CSV: ") + std::strerror(err)));
    }
    struct stat held;
    struct stat named;
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      return fd;
    ::close(fd);
  }
  throw InputError(where(path, 0, "the CSV keeps being replaced while this sweep opens it"));
}

}  // namespace

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> cols = {"run_key",
                                                "group_key",
                                                "n",
                                                "boundary",
                                                "k",
                                                "map_family",
                                                "map",
                                                "goal",
                                                "process",
                                                "model",
                                                "v_gate_volt",
                                                "c_node_farad",
                                                "r_on_ohm",
                                                "adc_bits",
                                                "adc",
                                                "adcs",
                                                "lsb_volt",
                                                "a_vt_volt_um",
                                                "mismatch_seed",
                                                "leakage",
                                                "clamp_topology",
                                                "complete",
                                                "status",
                                                "settled",
                                                "settle_tol_volt",
                                                "settling_time_s",
                                                "tau1_theory_s",
                                                "settle_theory_s",
                                                "settle_ratio",
                                                "steps",
                                                "free_cells",
                                                "reachable_cells",
                                                "valid_cells",
                                                "stuck_cells",
                                                "validity_percent",
                                                "rounds",
                                                "chip_time_s",
                                                "min_drop_volt",
                                                "min_drop_lsb",
                                                "drop_p10_volt",
                                                "wall_s"};
  return cols;
}

std::vector<std::string> csv_row(const RunSpec& run, const SweepSettings& st, const RunResult& r) {
  const bool has_goal = run.goal != GoalPlacement::None;
  const bool measured = r.status.rfind("error", 0) != 0;
  return {run_key(run, st),
          group_key(run, st),
          integer(run.n),
          std::string(to_string(run.boundary)),
          run.boundary == BoundaryMix::Mixed ? num(run.k) : "",
          to_string(run.map.family),
          run.map.label(),
          to_string(run.goal),
          run.process,
          emulator::to_string(run.model),
          num(run.v_gate_volt),
          num(run.c_node_farad),
          num(r.r_on_ohm),
          std::to_string(run.adc_bits),
          to_string(run.adc),
          std::to_string(run.adcs),
          num(r.lsb_volt),
          num(run.a_vt_volt_um),
          run.a_vt_volt_um > 0.0 ? std::to_string(run.mismatch_seed) : "",
          run.leakage ? "1" : "0",
          emulator::to_string(run.clamp_topology),
          run.complete ? "1" : "0",
          r.status,
          r.settled ? "1" : "0",
          num(r.settle_tol_volt),
          measured ? num(r.settling_time_s) : "",
          num(r.tau1_theory_s),
          num(r.settle_theory_s),
          measured && r.settle_theory_s > 0 ? num(r.settling_time_s / r.settle_theory_s) : "",
          measured ? std::to_string(r.steps) : "",
          measured ? integer(r.free_cells) : "",
          measured && has_goal ? integer(r.reachable_cells) : "",
          measured && has_goal ? integer(r.valid_cells) : "",
          measured && has_goal ? integer(r.stuck_cells) : "",
          measured && has_goal && r.validity_percent >= 0 ? num(r.validity_percent) : "",
          measured && run.complete ? std::to_string(r.rounds) : "",
          measured && run.complete ? num(r.chip_time_s) : "",
          measured && has_goal ? num(r.min_drop_volt) : "",
          measured && has_goal ? num(r.min_drop_lsb) : "",
          measured && has_goal ? num(r.drop_p10_volt) : "",
          num(r.wall_s)};
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line += ',';
    const std::string& f = fields[i];
    if (f.find_first_of(",\"\n\r") == std::string::npos) {
      line += f;
    } else {
      line += '"';
      for (char ch : f) {
        if (ch == '"') line += '"';
        line += (ch == '\n' || ch == '\r') ? ' ' : ch;
      }
      line += '"';
    }
  }
  line += '\n';
  return line;
}

std::vector<std::string> csv_split(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          out.back() += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        out.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.emplace_back();
    } else {
      out.back() += ch;
    }
  }
  return out;
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(where(path, 1, "no column '" + name + "' in the header"));
}

CsvTable read_csv(const std::string& path) {
  const std::string text = read_input_file(path, default_input_limits().max_text_bytes);
  CsvTable t;
  t.path = path;
  long lineno = 0;
  // A last line without its newline was partially written (the process died in its write): it
  // is ignored, as the resume truncates it.
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    const std::string line = text.substr(start, nl - start);
    start = nl + 1;
    ++lineno;
    if (lineno == 1) {
      t.header = csv_split(line);
      continue;
    }
    auto f = csv_split(line);
    if (f.size() != t.header.size())
      throw InputError(
          where(path, lineno,
                std::to_string(f.size()) + " fields, the header has " + std::to_string(t.header.size())));
    t.rows.push_back(std::move(f));
  }
  if (t.header.empty()) throw InputError(where(path, 0, "empty CSV (no header)"));
  return t;
}

CsvSink::CsvSink(const std::string& path, std::size_t* truncated_bytes) : path_(path) {
  if (truncated_bytes) *truncated_bytes = 0;
  // The lock first: nothing is read or changed before this sweep owns the file.
  fd_ = open_locked(path);
  try {
    const std::string content = read_all(fd_, path);
    std::size_t size = content.size();
    if (!content.empty()) {
      // Everything is checked before anything changes: a file that is not a CSV of this sweep
      // stays byte for byte as it was.
      Existing e = check_existing(content, path);
      done_ = std::move(e.keys);
      if (e.complete < content.size()) {
        // A partial last line: the process died between the start and the end of its write.
        if (::ftruncate(fd_, static_cast<off_t>(e.complete)) != 0)
          throw InputError(
              where(path, 0, std::string("cannot truncate its partial last line: ") + std::strerror(errno)));
        sync_fd(fd_, path);
        if (truncated_bytes) *truncated_bytes = content.size() - e.complete;
        size = e.complete;
      }
      if (e.version + 1 < kVersions) {
        // Rewritten whole into a temporary file and renamed over the old one: a kill leaves
        // either. The temporary is locked before it gets the name, so the lock never lapses.
        const std::string tmp = path + ".migrating";
        const int tfd = ::open(tmp.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
        if (tfd < 0 || ::flock(tfd, LOCK_EX | LOCK_NB) != 0) {
          if (tfd >= 0) ::close(tfd);
          throw InputError(
              where(tmp, 0, std::string("cannot write the migrated CSV: ") + std::strerror(errno)));
        }
        try {
          write_all(tfd, migrated_content(content.substr(0, e.complete), e.version), tmp, "the migrated CSV");
          sync_fd(tfd, tmp);
        } catch (...) {
          ::close(tfd);
          throw;
        }
        if (::rename(tmp.c_str(), path.c_str()) != 0) {
          const int err = errno;
          ::close(tfd);
          throw InputError(
              where(path, 0, std::string("cannot replace it with the migrated CSV: ") + std::strerror(err)));
        }
        ::close(fd_);
        fd_ = tfd;
        sync_folder(path);
        migrated_ = true;
      }
    }
    if (size == 0) {
      // A new file, an empty one, or one that held only a header cut inside its write.
      std::lock_guard<std::mutex> lock(mutex_);
      write_all(fd_, csv_line(csv_columns()), path, "the CSV header");
      sync_fd(fd_, path);
      sync_folder(path);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

CsvSink::~CsvSink() {
  if (fd_ < 0) return;
  ::fsync(fd_);  // sync() reports a failure; here the rows of a failed sweep are kept if possible
  ::close(fd_);
}

bool CsvSink::has(const std::string& key) {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_.count(key) > 0;
}

void CsvSink::append(const std::vector<std::string>& fields) {
  const std::string line = csv_line(fields);
  std::lock_guard<std::mutex> lock(mutex_);
  // One write of the whole line (O_APPEND): a kill can cut it only at its end, which the next
  // open truncates. A short write (disk full) is finished or reported.
  write_all(fd_, line, path_, "a row");
  done_.insert(fields[0]);
}

void CsvSink::sync() {
  std::lock_guard<std::mutex> lock(mutex_);
  sync_fd(fd_, path_);
}

}  // namespace hfgrid::sweep
