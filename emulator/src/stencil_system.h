// The nodal conductance matrix G = -dI/dv as an Eigen sparse matrix on the network's pattern
// (symmetrised for the MOSFET model), input of the grid multigrid preconditioner.
#pragma once

#include <vector>

#include "hfgrid/core/laplace_system.h"
#include "hfgrid/emulator/network.h"

namespace hfgrid::emulator::detail {

/// -J over every state node as an Eigen matrix (the nodal conductance matrix, siemens), from the
/// Jacobian values `jac_siemens` on the network's pattern. Symmetrised as (G + G^T) / 2 when
/// `symmetrise` (the MOSFET model's Jacobian is not symmetric).
SparseMatrix conductance_matrix(const Network& net, const double* jac_siemens, bool symmetrise);

}  // namespace hfgrid::emulator::detail
