#include "fuzz_util.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "private_temp.h"

namespace hfgrid::fuzz {

const std::string& temp_dir() {
  // testbench/support's private folder: mkdtemp(3) under $TMPDIR, removed at exit.
  static const test::PrivateTempDir dir("hfgrid_fuzz");
  static const std::string path = dir.path().string();
  return path;
}

std::string temp_path(std::string_view name) { return temp_dir() + "/" + std::string(name); }

std::string write_input(std::string_view name, std::string_view bytes) {
  const std::string path = temp_path(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) fail("cannot write the input file " + path);
  return path;
}

std::string write_input(std::string_view name, const std::uint8_t* data, std::size_t size) {
  return write_input(name, std::string_view(reinterpret_cast<const char*>(data), size));
}

void remove_input(std::string_view name) {
  std::error_code ec;
  std::filesystem::remove(temp_path(name), ec);
  if (ec) fail("cannot remove " + temp_path(name) + ": " + ec.message());
}

std::string read_back(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read back " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void fail(const std::string& what) {
  std::fprintf(stderr, "hfgrid fuzz: check failed: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace hfgrid::fuzz
