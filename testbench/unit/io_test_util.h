// Helpers of the map-format and field-I/O tests: a temporary folder per test, file writing, and
// a check that an InputError names what it must.
#pragma once

#include "expect_error.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "hfgrid/core/error.h"
#include "private_temp.h"

namespace hfgrid::test {

/// A fresh private folder for one test (private_temp.h), removed with everything in it.
class TempDir : public PrivateTempDir {
 public:
  TempDir() : PrivateTempDir("hfgrid_io") {}
};

inline void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  ASSERT_TRUE(out.good()) << path;
}

inline std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Writes `bytes` to DIR/NAME and expects `read(path)` to throw an InputError whose message
/// names the file and contains every one of `parts`.
inline void expect_file_error(const TempDir& dir, const std::string& name, const std::string& bytes,
                              const std::function<void(const std::string&)>& read,
                              std::initializer_list<std::string> parts) {
  const auto path = dir.file(name);
  write_bytes(path, bytes);
  std::vector<std::string> all{path};
  all.insert(all.end(), parts.begin(), parts.end());
  SCOPED_TRACE(name);
  expect_input_error([&] { read(path); }, all);
}

}  // namespace hfgrid::test
