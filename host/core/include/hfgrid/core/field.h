// A harmonic field over a grid, and the problem that produces it: the grid, its goals, and the
// boundary mix phi = k phi_D + (1 - k) phi_N (Connolly & Grupen 1993, eq. (9)).
#pragma once

#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/core/solver.h"

namespace hfgrid {

/// How obstacles are treated: all Dirichlet, all Neumann, both superposed (eq. 9), or as the
/// grid gives them (a `.npy` of cell-kind codes may hold both kinds).
enum class BoundaryMix { Dirichlet, Neumann, Mixed, Given };

BoundaryMix parse_boundary_mix(const std::string& text, const std::string& what = "--bc");
std::string_view to_string(BoundaryMix mix);

/// A field over every cell of a grid, stored as u = 1 - phi (see laplace_system.h).
struct Field {
  GridShape shape;
  std::vector<double> u;

  double phi(Index cell) const { return 1.0 - u[static_cast<std::size_t>(cell)]; }
  std::vector<double> phi_values() const;
};

/// Marks `goals` as goal cells of `grid`. A goal outside the grid is an InputError; a goal on an
/// obstacle is dropped with a warning appended to `warnings` (inaccessible, paper Fig. 2); an
/// InputError if no goal remains. Returns the number of goals placed.
std::size_t place_goals(Grid& grid, const std::vector<Coord>& goals, std::vector<std::string>& warnings);

struct FieldResult {
  Field field;
  SolveReport report;    ///< the combined report (iterations and seconds summed over parts)
  Index free_cells = 0;  ///< cells of kind Free
};

/// Solves the problem on `grid` (goals already placed). With BoundaryMix::Dirichlet or ::Neumann
/// every obstacle takes that condition; with ::Mixed both are solved and superposed with `k`;
/// with ::Given every obstacle keeps its own kind.
FieldResult compute_field(const Grid& grid, BoundaryMix mix, double k, Method method,
                          const SolverParams& params = {});

/// eq. (9): u = k u_D + (1 - k) u_N, cell by cell (the same combination as for phi).
Field superpose(const Field& dirichlet, const Field& neumann, double k);

}  // namespace hfgrid
