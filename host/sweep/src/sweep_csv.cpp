// The sweep's resumable CSV (see sweep_csv.h).
#include "hfgrid/sweep/sweep_csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hfgrid/core/error.h"

namespace hfgrid::sweep {

namespace {

std::string num(double x) {
  if (!std::isfinite(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string integer(Index x) { return std::to_string(x); }

/// A CSV written before the `adc` column existed (the same columns without it): inserts the
/// column, "ideal" in every row (the only path then), in place. False for any other header.
bool migrate_legacy(std::string& content) {
  std::vector<std::string> legacy = csv_columns();
  const auto at = std::find(legacy.begin(), legacy.end(), "adc");
  const auto col = static_cast<std::size_t>(at - legacy.begin());
  legacy.erase(at);
  const std::string legacy_header = csv_line(legacy);
  if (content.compare(0, legacy_header.size(), legacy_header) != 0) return false;
  std::istringstream lines(content.substr(legacy_header.size()));
  std::string out = csv_line(csv_columns()), line;
  while (std::getline(lines, line)) {
    auto f = csv_split(line);
    if (f.size() != legacy.size()) return false;  // reported by the caller as a foreign header
    f.insert(f.begin() + static_cast<std::ptrdiff_t>(col), "ideal");
    out += csv_line(f);
  }
  content = std::move(out);
  return true;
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
                                                "lsb_volt",
                                                "a_vt_volt_um",
                                                "mismatch_seed",
                                                "leakage",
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
          num(r.lsb_volt),
          num(run.a_vt_volt_um),
          run.a_vt_volt_um > 0.0 ? std::to_string(run.mismatch_seed) : "",
          run.leakage ? "1" : "0",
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where(path, 0, "cannot read the CSV"));
  CsvTable t;
  t.path = path;
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (in.eof()) break;  // no newline after it: a partially written line, ignored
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
  const std::string header = csv_line(csv_columns());
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  std::uintmax_t size = exists ? std::filesystem::file_size(path, ec) : 0;
  if (exists && size > 0) {
    std::string content;
    {
      std::ifstream in(path, std::ios::binary);
      if (!in) throw InputError(where(path, 0, "cannot read the CSV to resume it"));
      std::stringstream ss;
      ss << in.rdbuf();
      content = ss.str();
    }
    // A partial last line: the process died between the start and the end of its write.
    const std::size_t last_nl = content.rfind('\n');
    const std::size_t keep = last_nl == std::string::npos ? 0 : last_nl + 1;
    if (keep < content.size()) {
      std::filesystem::resize_file(path, keep, ec);
      if (ec) throw InputError(where(path, 0, "cannot truncate its partial last line: " + ec.message()));
      if (truncated_bytes) *truncated_bytes = content.size() - keep;
      content.resize(keep);
    }
    size = keep;
    if (!content.empty() && content.compare(0, header.size(), header) != 0 && migrate_legacy(content)) {
      // Rewritten whole into a temporary file and renamed over the old one: a kill leaves either.
      const std::string tmp = path + ".migrating";
      {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << content;
        if (!out.flush()) throw InputError(where(tmp, 0, "cannot write the migrated CSV"));
      }
      std::filesystem::rename(tmp, path, ec);
      if (ec) throw InputError(where(path, 0, "cannot replace it with the migrated CSV: " + ec.message()));
      migrated_ = true;
      size = content.size();
    }
    if (!content.empty()) {
      if (content.compare(0, header.size(), header) != 0)
        throw InputError(
            where(path, 1, "not a sweep CSV of this version (its header differs); use another --out"));
      std::istringstream lines(content.substr(header.size()));
      std::string line;
      long lineno = 1;
      const std::size_t ncol = csv_columns().size();
      while (std::getline(lines, line)) {
        ++lineno;
        const auto f = csv_split(line);
        if (f.size() != ncol)
          throw InputError(
              where(path, lineno, std::to_string(f.size()) + " fields, expected " + std::to_string(ncol)));
        done_.insert(f[0]);
      }
    }
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(where(path, 0, std::string("cannot open for writing: ") + std::strerror(errno)));
  if (size == 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ssize_t n = ::write(fd_, header.data(), header.size());
    if (n != static_cast<ssize_t>(header.size())) throw Error(path + ": cannot write the CSV header");
  }
}

CsvSink::~CsvSink() {
  if (fd_ >= 0) ::close(fd_);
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
  std::size_t off = 0;
  while (off < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(path_ + ": cannot append a row: " + std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
  done_.insert(fields[0]);
}

}  // namespace hfgrid::sweep
