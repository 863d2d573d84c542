// Included first in every translation unit of the core's x86-64-v3 variant (host/core/CMakeLists.txt,
// `-include`): Eigen for the baseline instruction set, then everything else for x86-64-v3.
//
// The variant must keep the baseline's ABI, because its callers (every other hfgrid library, the
// tests, the Python module, a consumer) are built for the baseline and pass Eigen objects to it
// and back. Eigen's ABI follows the compiler's ISA macros: with __AVX__ its heap blocks are
// aligned to 32 bytes by its own allocator, which stores the block's start before it, and its
// evaluators assume that alignment (Eigen/src/Core/util/ConfigureVectorization.h,
// EIGEN_DEFAULT_ALIGN_BYTES; Memory.h, handmade_aligned_malloc), so a vector resized on one side
// and freed on the other is a double free. Eigen is therefore included here, before the target
// pragma, and its include guards keep the later includes from compiling it again; the pragma then
// makes every function defined after it (hfgrid's kernels, in the .cpp files and the core's
// headers) x86-64-v3 code (GCC manual, "Function Specific Option Pragmas": it also defines
// __AVX2__, __FMA__, ... from here on). Eigen's own code stays SSE2; GCC inlines it into the
// x86-64-v3 functions (a callee's ISA may be a subset of its caller's).
//
// The same holds for every other library's inline code: a function of the standard library or
// of a third-party header compiled after the pragma becomes x86-64-v3 code, and an always_inline
// one can then no longer be inlined into its baseline callers of the same header (a compile
// error). So every header the core includes from outside hfgrid comes first, here.
#pragma once

#include <camd.h>
#include <cholmod.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <omp.h>
#include <png.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#pragma GCC target("arch=x86-64-v3")
