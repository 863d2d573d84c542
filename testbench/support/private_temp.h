// Private temporary folders for the tests and benchmarks. A fixed or guessable name in the shared
// temporary folder can be pre-created or linked by another user; mkdtemp(3) makes a new folder
// with an unpredictable name and mode 0700 instead, and nothing in it can be planted or replaced.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace hfgrid::test {

/// A fresh private folder under $TMPDIR (default /tmp), removed with everything in it.
class PrivateTempDir {
 public:
  explicit PrivateTempDir(const std::string& prefix = "hfgrid") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ~PrivateTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  PrivateTempDir(const PrivateTempDir&) = delete;
  PrivateTempDir& operator=(const PrivateTempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// DIR/NAME as a string.
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

/// The process's own private folder, made at first use and removed at exit: for helpers that
/// hand out paths (`process_temp_dir() / "x.csv"`) rather than own a folder.
inline const std::filesystem::path& process_temp_dir() {
  static const PrivateTempDir dir("hfgrid_test");
  return dir.path();
}

}  // namespace hfgrid::test
