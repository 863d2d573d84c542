#include "stencil_system.h"

namespace hfgrid::emulator::detail {

SparseMatrix conductance_matrix(const Network& net, const double* jac, bool symmetrise) {
  const Index ns = net.states();
  SparseMatrix g(static_cast<int>(ns), static_cast<int>(ns));
  g.resizeNonZeros(static_cast<Eigen::Index>(net.nnz()));
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  for (Index c = 0; c <= ns; ++c) g.outerIndexPtr()[c] = static_cast<int>(cp[static_cast<std::size_t>(c)]);
  for (std::int64_t k = 0; k < net.nnz(); ++k) {
    g.innerIndexPtr()[k] = static_cast<int>(ri[static_cast<std::size_t>(k)]);
    g.valuePtr()[k] = -jac[k];
  }
  if (!symmetrise) return g;
  SparseMatrix gt = g.transpose();
  SparseMatrix s = 0.5 * (g + gt);
  return s;
}

}  // namespace hfgrid::emulator::detail
