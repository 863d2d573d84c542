#include "hfgrid/core/suitesparse_library.h"

#include <dlfcn.h>

#include <string>

#include "hfgrid/core/error.h"

namespace hfgrid::suitesparse {

namespace {

// The libraries' sonames, read from the libraries found at configure time (FindSuiteSparse.cmake).
constexpr const char* kOpenBlas = HFGRID_OPENBLAS_SONAME;
constexpr const char* kCholmod = HFGRID_CHOLMOD_SONAME;
constexpr const char* kCamd = HFGRID_CAMD_SONAME;

std::string loader_message() {
  const char* why = dlerror();
  return why != nullptr ? why : "unknown reason";
}

void* open(const char* soname, int scope) {
  void* h = dlopen(soname, RTLD_NOW | scope);
  if (h == nullptr) throw Error("cannot load " + std::string(soname) + ": " + loader_message());
  return h;
}

template <class F>
void bind(void* lib, const char* soname, const char* symbol, F& f) {
  dlerror();  // clear: a symbol's address is never null here, but dlsym's contract is the message
  void* p = dlsym(lib, symbol);
  if (p == nullptr)
    throw Error(std::string(soname) + " has no entry point " + symbol + ": " + loader_message());
  f = reinterpret_cast<F>(p);
}

Library load() {
  // OpenBLAS into the global scope first: CHOLMOD's dgemm_ and friends resolve to the first
  // definition in the global scope, ahead of the BLAS it names itself (libblas.so.3).
  open(kOpenBlas, RTLD_GLOBAL);
  void* cholmod = open(kCholmod, RTLD_LOCAL);
  void* camd = open(kCamd, RTLD_LOCAL);
  Library l{};
  bind(cholmod, kCholmod, "cholmod_start", l.start);
  bind(cholmod, kCholmod, "cholmod_finish", l.finish);
  bind(cholmod, kCholmod, "cholmod_analyze_p", l.analyze_p);
  bind(cholmod, kCholmod, "cholmod_factorize", l.factorize);
  bind(cholmod, kCholmod, "cholmod_copy_factor", l.copy_factor);
  bind(cholmod, kCholmod, "cholmod_free_factor", l.free_factor);
  bind(cholmod, kCholmod, "cholmod_solve2", l.solve2);
  bind(cholmod, kCholmod, "cholmod_free_dense", l.free_dense);
  bind(cholmod, kCholmod, "cholmod_l_start", l.l_start);
  bind(cholmod, kCholmod, "cholmod_l_finish", l.l_finish);
  bind(cholmod, kCholmod, "cholmod_l_analyze", l.l_analyze);
  bind(cholmod, kCholmod, "cholmod_l_factorize", l.l_factorize);
  bind(cholmod, kCholmod, "cholmod_l_solve", l.l_solve);
  bind(cholmod, kCholmod, "cholmod_l_free_dense", l.l_free_dense);
  bind(cholmod, kCholmod, "cholmod_l_free_factor", l.l_free_factor);
  bind(camd, kCamd, "camd_defaults", l.camd_defaults);
  bind(camd, kCamd, "camd_order", l.camd_order);
  return l;  // the libraries stay loaded for the life of the process
}

}  // namespace

const Library& library() {
  static const Library lib = load();  // a failed load throws and is tried again at the next call
  return lib;
}

}  // namespace hfgrid::suitesparse
