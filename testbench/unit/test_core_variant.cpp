// Which build of libhfgrid_core the dynamic loader chose (host/core/CMakeLists.txt): the
// x86-64-v3 variant from lib/glibc-hwcaps/x86-64-v3/ on a CPU of that level, unless
// GLIBC_TUNABLES masks AVX2 from the loader (the *.baseline_core runs of the suite do), and the
// baseline from lib/ otherwise.
#include <gtest/gtest.h>
#include <link.h>

#include <cstdlib>
#include <string>

#include "hfgrid/core/grid.h"

namespace hfgrid {
namespace {

std::string loaded_core_path() {
  std::string path;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        const std::string name = info->dlpi_name != nullptr ? info->dlpi_name : "";
        if (name.find("libhfgrid_core.so") == std::string::npos) return 0;
        *static_cast<std::string*>(out) = name;
        return 1;
      },
      &path);
  return path;
}

TEST(CoreVariant, TheLoaderPicksTheBuildForThisCpu) {
  (void)GridShape({2, 2}).size();  // the core is linked and loaded
  const std::string path = loaded_core_path();
  ASSERT_FALSE(path.empty()) << "libhfgrid_core is not among the loaded objects";
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool masked = tunables != nullptr && std::string(tunables).find("-AVX2") != std::string::npos;
#if defined(__x86_64__)
  __builtin_cpu_init();
  const bool v3_cpu = __builtin_cpu_supports("x86-64-v3") != 0;
#else
  const bool v3_cpu = false;
#endif
  const bool want_v3 = HFGRID_HWCAPS_V3 && v3_cpu && !masked;
  EXPECT_EQ(path.find("/glibc-hwcaps/x86-64-v3/") != std::string::npos, want_v3)
      << path << " (built with the variant: " << HFGRID_HWCAPS_V3 << ", x86-64-v3 CPU: " << v3_cpu
      << ", AVX2 masked: " << masked << ")";
}

}  // namespace
}  // namespace hfgrid
