// The replay driver of the fuzz targets in the ordinary (GCC) build: runs LLVMFuzzerTestOneInput
// over every file of the corpus folders (or single files) given on the command line, in sorted
// order, and prints how many it ran. A target reports a bug by aborting (or a crash), which ends
// this program with the name of the input that did it; a target that returns nonzero, an
// unreadable argument, or no input at all is an error too (exit 1). libFuzzer's own binaries do
// the same with `-runs=0` (docs/fuzzing.md). As `make fuzz` bounds each input (-timeout=10,
// -malloc_limit_mb=1024), an input that takes more than kMaxSeconds or lifts the process's peak
// resident memory above kMaxRssMb is an error too. There is no malloc hook here: the peak RSS
// stands in for the allocation limit, at half of it, so that an allocation near the limit that
// is touched only in part still shows (the seeds peak at a few MiB).
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

constexpr double kMaxSeconds = 10;  // make fuzz's -timeout
constexpr long kMaxRssMb = 512;     // half of make fuzz's -malloc_limit_mb

/// The process's peak resident set so far, MiB (getrusage(2): ru_maxrss in KiB on Linux).
long peak_rss_mb() {
  rusage u = {};
  ::getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

// The input being replayed, for the fatal-signal handler (a fixed buffer: the handler may only
// call async-signal-safe functions).
char g_current[4096] = "";

void on_fatal_signal(int sig) {
  const char head[] = "\nreplay: fatal signal while running ";
  (void)!::write(STDERR_FILENO, head, sizeof head - 1);
  (void)!::write(STDERR_FILENO, g_current, std::strlen(g_current));
  (void)!::write(STDERR_FILENO, "\n", 1);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...\n", argv[0]);
    return 1;
  }
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg = argv[i];
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      for (const auto& e : fs::directory_iterator(arg, ec))
        if (e.is_regular_file()) inputs.push_back(e.path());
      if (ec) {
        std::fprintf(stderr, "replay: cannot list %s: %s\n", argv[i], ec.message().c_str());
        return 1;
      }
    } else if (fs::is_regular_file(arg, ec)) {
      inputs.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s is neither a folder nor a file\n", argv[i]);
      return 1;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs in the arguments: nothing was tested\n");
    return 1;
  }
  std::sort(inputs.begin(), inputs.end());
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(sig, on_fatal_signal);

  for (const fs::path& p : inputs) {
    std::snprintf(g_current, sizeof g_current, "%s", p.c_str());
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.eof() && !in) {
      std::fprintf(stderr, "replay: cannot read %s\n", p.c_str());
      return 1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc != 0) {
      std::fprintf(stderr, "replay: %s: the target returned %d (expected 0)\n", p.c_str(), rc);
      return 1;
    }
    if (seconds > kMaxSeconds) {
      std::fprintf(stderr, "replay: %s: took %.1f s (limit %.0f s): a hang\n", p.c_str(), seconds,
                   kMaxSeconds);
      return 1;
    }
    if (const long rss = peak_rss_mb(); rss > kMaxRssMb) {
      std::fprintf(stderr, "replay: %s: raised the peak resident memory to %ld MiB (limit %ld MiB)\n",
                   p.c_str(), rss, kMaxRssMb);
      return 1;
    }
  }
  std::printf("replay: %zu inputs ran\n", inputs.size());
  return 0;
}
