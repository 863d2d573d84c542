// libFuzzer target: the sweep's CSV as an input (host/sweep/src/sweep_csv.cpp,
// sweep_driver.cpp), on arbitrary bytes as an existing --out file:
// 1. read_csv, then the growth-exponent fits and size limits that `--plots` computes from it;
// 2. the resume: run_sweep with a config of no runs, which opens the file as a sweep resuming
//    it would (CsvSink: lock, check the whole file, cut a partial last line, migrate a legacy
//    header, write the header of a new file) and runs nothing.
// Expected outcomes: InputError, or a result. Checked (sweep_csv.h): a refused file is left
// byte for byte as it was; an accepted one ends as the header of this version plus the
// complete rows, each with the header's number of fields, and unless it was migrated it is the
// file's complete lines, unchanged, with truncated_bytes the partial line cut; opening it again
// changes nothing.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/sweep/sweep_csv.h"
#include "hfgrid/sweep/sweep_driver.h"
#include "hfgrid/sweep/sweep_plots.h"

namespace {

/// Opens `path` as a resumed sweep of no runs would; false when refused with InputError.
bool resume(const std::string& path, hfgrid::sweep::DriverSummary* summary) {
  hfgrid::sweep::SweepConfig none;  // no path: the --out-is-the-config check does not apply
  hfgrid::sweep::DriverOptions opt;
  opt.out = path;
  opt.jobs = 1;
  opt.log = [](const std::string&) {};
  try {
    *summary = hfgrid::sweep::run_sweep(none, opt);
  } catch (const hfgrid::InputError&) {
    return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  using namespace hfgrid::sweep;
  const std::string original(reinterpret_cast<const char*>(data), size);
  const std::string path = fuzz::write_input("out.csv", original);

  try {
    const CsvTable table = read_csv(path);
    fuzz::check(!table.header.empty(), "a table has a header");
    for (const auto& row : table.rows)
      fuzz::check(row.size() == table.header.size(), "rows as wide as the header");
    (void)fit_exponents(table);
    (void)size_limits(table);
  } catch (const InputError&) {
  }

  fuzz::remove_input("out.csv.migrating");
  DriverSummary first;
  if (!resume(path, &first)) {
    fuzz::check(fuzz::read_back(path) == original, "a refused CSV is left byte for byte as it was");
    return 0;
  }
  const std::string after = fuzz::read_back(path);
  const std::string header = csv_line(csv_columns());
  fuzz::check(after.compare(0, header.size(), header) == 0,
              "a resumed CSV starts with this version's header");
  fuzz::check(!after.empty() && after.back() == '\n', "a resumed CSV ends with a complete line");
  for (std::size_t pos = header.size(); pos < after.size();) {
    const std::size_t end = after.find('\n', pos);
    fuzz::check(csv_split(after.substr(pos, end - pos)).size() == csv_columns().size(),
                "every row of a resumed CSV has the header's fields");
    pos = end + 1;
  }
  const std::size_t last_nl = original.rfind('\n');
  const std::size_t complete = last_nl == std::string::npos ? 0 : last_nl + 1;
  fuzz::check(first.truncated_bytes == original.size() - complete, "truncated_bytes is the partial line cut");
  fuzz::check(first.total == 0 && first.ran == 0, "a config of no runs runs nothing");
  const bool legacy = complete > 0 && original.compare(0, header.size(), header) != 0;
  if (!legacy)
    fuzz::check(after == (complete == 0 ? header : original.substr(0, complete)),
                "resuming keeps the complete lines unchanged (or writes the header of a new file)");

  DriverSummary second;
  fuzz::check(resume(path, &second), "a resumed CSV opens again");
  fuzz::check(second.truncated_bytes == 0 && fuzz::read_back(path) == after,
              "opening it again changes nothing");
  return 0;
}
