// Move-only RAII owners of SUNDIALS handles and the one return-flag check.
//
// Setup order (SUNDIALS' own): context -> vectors -> integrator -> sparse matrix -> linear
// solver -> Jacobian. Destruction runs in reverse member order of whoever owns them.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <string>
#include <utility>

#include "hfgrid/core/error.h"

namespace hfgrid::emulator::detail {

/// Raises hfgrid::Error naming the SUNDIALS call when `flag` is negative (SUNDIALS' failure
/// convention); returns the flag otherwise (warnings are positive).
inline int check(int flag, const char* call) {
  if (flag < 0) throw Error(std::string("SUNDIALS ") + call + " failed with flag " + std::to_string(flag));
  return flag;
}
/// The same for constructors that return a null pointer on failure.
template <class T>
T* check_ptr(T* p, const char* call) {
  if (!p) throw Error(std::string("SUNDIALS ") + call + " returned null (out of memory or bad arguments)");
  return p;
}

template <class T, void (*Free)(T)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(T h) : h_(h) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (h_) Free(h_);
    h_ = nullptr;
  }
  T get() const { return h_; }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  T h_ = nullptr;
};

inline void free_context(SUNContext c) { SUNContext_Free(&c); }
inline void free_vector(N_Vector v) { N_VDestroy(v); }
inline void free_matrix(SUNMatrix m) { SUNMatDestroy(m); }
inline void free_solver(SUNLinearSolver s) { SUNLinSolFree(s); }
inline void free_cvode(void* mem) { CVodeFree(&mem); }

using Context = Handle<SUNContext, free_context>;
using Vector = Handle<N_Vector, free_vector>;
using Matrix = Handle<SUNMatrix, free_matrix>;
using LinearSolver = Handle<SUNLinearSolver, free_solver>;
using CvodeMem = Handle<void*, free_cvode>;

inline Context make_context() {
  SUNContext c = nullptr;
  check(SUNContext_Create(nullptr, &c), "SUNContext_Create");
  return Context(c);
}

}  // namespace hfgrid::emulator::detail
