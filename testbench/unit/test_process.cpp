// Child processes without a shell (process.h): every argument reaches the child verbatim, so text
// with shell syntax in it is data, never a command.
#include "hfgrid/core/process.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "hfgrid/core/error.h"
#include "private_temp.h"

namespace hfgrid {
namespace {

TEST(Process, ArgumentsWithShellSyntaxReachTheChildVerbatim) {
  const test::PrivateTempDir dir("hfgrid_process");
  const std::string planted = dir.file("planted");
  ProcessOptions po;
  po.capture_output = true;
  po.working_dir = dir.path().string();
  // What a shell would run: `touch planted`, $(touch planted), a second command after ';'.
  const std::vector<std::string> args = {"/bin/echo", "a; touch planted", "$(touch planted)",
                                         "`touch planted`", "x\ny' \"z"};
  const ProcessResult r = run_process(args, po);
  EXPECT_TRUE(r.ok()) << r.describe();
  EXPECT_EQ(r.output, "a; touch planted $(touch planted) `touch planted` x\ny' \"z\n");
  EXPECT_FALSE(std::filesystem::exists(planted));
}

TEST(Process, ExitStatusSignalWorkingFolderAndEnvironment) {
  const test::PrivateTempDir dir("hfgrid_process");
  ProcessOptions po;
  po.capture_output = true;
  EXPECT_EQ(run_process({"/bin/sh", "-c", "exit 3"}, po).exit_code, 3);
  const ProcessResult killed = run_process({"/bin/sh", "-c", "kill -9 $$"}, po);
  EXPECT_EQ(killed.signal, 9);
  EXPECT_EQ(killed.describe(), "killed by signal 9");
  EXPECT_FALSE(killed.ok());
  po.working_dir = dir.path().string();
  po.search_path = true;
  po.env = {"HFGRID_PROCESS_TEST=one two", "HOME=/nonexistent"};
  const ProcessResult r = run_process({"sh", "-c", "pwd; echo \"$HFGRID_PROCESS_TEST\"; echo \"$HOME\""}, po);
  EXPECT_EQ(r.output, std::filesystem::canonical(dir.path()).string() + "\none two\n/nonexistent\n");
}

TEST(Process, OutputIsBoundedToItsTailOrWrittenToAFile) {
  const test::PrivateTempDir dir("hfgrid_process");
  ProcessOptions po;
  po.capture_output = true;
  po.max_output_bytes = 1000;
  // 3 MB of output, then a last line: only the tail is kept, and the child is not blocked.
  const ProcessResult r = run_process({"/bin/sh", "-c", "head -c 3000000 /dev/zero; echo; echo last"}, po);
  EXPECT_TRUE(r.ok());
  ASSERT_EQ(r.output.size(), 1000u);
  EXPECT_EQ(r.output.substr(994), "\nlast\n");
  ProcessOptions to_file;
  to_file.output_file = dir.file("log.txt");
  EXPECT_TRUE(run_process({"/bin/sh", "-c", "echo out; echo err >&2"}, to_file).ok());
  EXPECT_EQ(std::filesystem::file_size(dir.file("log.txt")), 8u);
}

TEST(Process, AProgramThatCannotStartIsAnError) {
  EXPECT_THROW(run_process({"/nonexistent/program"}), Error);
  ProcessOptions po;
  po.search_path = true;
  EXPECT_THROW(run_process({"hfgrid-no-such-program-on-path"}, po), Error);
  EXPECT_THROW(run_process({}), Error);
}

}  // namespace
}  // namespace hfgrid
