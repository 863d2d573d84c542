#include "hfgrid/planner/wide_multigrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "hfgrid/core/error.h"
#include "hfgrid/core/laplace_system.h"
#include "hfgrid/core/multigrid_solver.h"
#include "hfgrid/core/stopwatch.h"

namespace hfgrid {

namespace {

using std::size_t;
constexpr auto uz = [](Index i) { return static_cast<size_t>(i); };

/// An unknown, a coordinate or a breadth-first depth in the per-unknown arrays: 32 bits
/// (assemble_laplace refuses systems of more than 2^31 / 17 unknowns). The searches read these
/// arrays in breadth-first order, one cache line per cell, so their size is their speed: with
/// 64-bit entries a 256^2 map's faces alone (1.5 MB) did not fit a core's 1 MiB L2 cache.
using Local = std::int32_t;

class LayeredSolve {
 public:
  LayeredSolve(const Grid& grid, const WideMultigridParams& p, WideMultigridStats& st)
      : grid_(grid), shape_(grid.shape()), p_(p), st_(st) {
    MultigridParams mg;
    mg.tol = p.tol;
    mg.threads = p.threads;
    mg.max_iter = 200;
    solver_ = std::make_unique<MultigridSolver>(mg);
  }

  WideField run() {
    sys_ = assemble_laplace(grid_, LaplaceForm::Stencil);
    const Index m = sys_.unknowns();
    st_.unknowns = m;
    // Per unknown, its 2n faces (the neighbouring unknown, kGoalFace, or -1 for the ring, an
    // obstacle or the cell itself) and its coordinates, read once in cell order (CellCursor: no
    // division per step).
    dims_ = shape_.dims();
    for (int a = 0; a < dims_; ++a)
      if (shape_.extent(a) > std::numeric_limits<Local>::max())
        throw InputError("wide field: grid " + shape_.to_string() + " has an axis of more than 2^31 cells");
    nbr_.resize(uz(m) * uz(2 * dims_));
    xyz_.resize(uz(m) * uz(dims_));
    for (CellCursor cur(shape_); cur.valid(); cur.next()) {
      const Index i = sys_.unknown_of_cell[uz(cur.cell())];
      if (i < 0) continue;
      for (int a = 0; a < dims_; ++a) {
        xyz_[uz(i * dims_ + a)] = static_cast<Local>(cur.coord(a));
        for (int d = 0; d < 2; ++d) {
          const Index nb = cur.neighbor(a, d == 0 ? -1 : 1);
          nbr_[uz(i * 2 * dims_ + 2 * a + d)] = nb < 0 || nb == cur.cell() ? Local{-1}
                                                : grid_[nb] == CellKind::Goal
                                                    ? kGoalFace
                                                    : static_cast<Local>(sys_.unknown_of_cell[uz(nb)]);
        }
      }
    }
    u_.assign(uz(m), Wide{});
    warm_.assign(uz(m), Wide{});
    accepted_.assign(uz(m), 0);
    has_data_.assign(uz(m), 0);
    stamp_.assign(uz(m), 0);
    depth_.assign(uz(m), 0);
    part_.assign(uz(m), 0);
    // The frontier: pending unknowns with a datum (a goal face or an accepted neighbour).
    std::vector<Index> frontier;
    for (Index i = 0; i < m; ++i)
      if (has_datum(i)) {
        frontier.push_back(i);
        has_data_[uz(i)] = 1;
      }
    Index window = kWhole;  // the first layer solves every unknown that a goal reaches at once
    while (!frontier.empty()) {
      if (p_.max_layers > 0 && st_.layers >= p_.max_layers)
        throw Error("wide field: cells still unresolved after " + std::to_string(p_.max_layers) + " layers");
      if (p_.max_work > 0.0 && gives_up(m)) {
        st_.abandoned = true;
        return {};
      }
      ++st_.layers;
      std::vector<Index> accepted_now;
      Index deepest = 0;
      Window w = search(frontier, window);
      widen(w, frontier, window);
      if (st_.layers == 1) reachable_ = static_cast<double>(w.cells.size());
      for (auto& part : components(w))
        deepest = std::max(deepest, solve_part(std::move(part), window, w, accepted_now));
      window = 3 * deepest + 16;
      accepted_count_ += static_cast<double>(accepted_now.size());
      // the next frontier: this one's cells still pending, and the pending neighbours of the
      // cells accepted now
      const std::uint32_t in = next_stamp();
      std::vector<Index> next;
      auto add = [&](Index j) {
        if (accepted_[uz(j)] || stamp_[uz(j)] == in) return;
        stamp_[uz(j)] = in;
        next.push_back(j);
      };
      for (Index i : frontier) add(i);
      for (Index i : accepted_now)
        if (!u_[uz(i)].is_zero()) each_neighbour(i, add);
      frontier.swap(next);
    }
    // Unknowns no goal reaches (their components carry data from none): u = 0, as accepted.
    WideField f{shape_, std::vector<Wide>(uz(shape_.size()))};
    for (Index c = 0; c < shape_.size(); ++c) {
      if (grid_[c] == CellKind::Goal) f.u[uz(c)] = Wide{1.0, 0};
      const Index i = sys_.unknown_of_cell[uz(c)];
      if (i >= 0) f.u[uz(c)] = u_[uz(i)];
    }
    return f;
  }

 private:
  static constexpr Index kWhole = std::numeric_limits<Index>::max();
  /// A solve cut off at a depth is kept when its values on the last ring of the cut are below
  /// accept * kCutTol: the cut (u = 0 beyond it) then changes an accepted value (>= accept) by
  /// at most about kCutTol / (2 a) relative, a the decay rate per cell there (maximum principle:
  /// the change is harmonic with boundary values u beyond the cut, about the ring's values / 2a).
  static constexpr double kCutTol = 1e-12;
  /// A solve that stalls near the round-off floor is still accurate enough for the cells it
  /// accepts (their relative error is about residual / accept).
  static constexpr double kStallOk = 1e-11;

  /// The pending unknowns within `depth` steps of `sources` (breadth-first, through pending
  /// unknowns), with their depths in depth_; `cut` when pending unknowns lie beyond. The search
  /// also finds the window's connected parts (links between two of its cells): each cell carries
  /// the source it was reached from (part_), and a link between cells of two sources joins their
  /// parts (union-find over the sources).
  struct Window {
    std::vector<Index> cells;  ///< by depth
    bool cut = false;
    std::uint32_t stamp = 0;  ///< stamp_ of the window's cells
  };
  Window search(const std::vector<Index>& sources, Index depth) {
    Window w;
    w.stamp = next_stamp();
    joined_.clear();
    for (Index i : sources) {
      if (accepted_[uz(i)] || stamp_[uz(i)] == w.stamp) continue;
      stamp_[uz(i)] = w.stamp;
      depth_[uz(i)] = 0;
      part_[uz(i)] = static_cast<Local>(joined_.size());
      joined_.push_back(static_cast<Local>(joined_.size()));
      w.cells.push_back(i);
    }
    for (std::size_t q = 0; q < w.cells.size(); ++q) {
      const Index i = w.cells[q];
      const Local label = part_[uz(i)] = root(part_[uz(i)]);  // labels stay near their roots
      const Index next_depth = Index{depth_[uz(i)]} + 1;
      each_neighbour(i, [&](Index j) {
        if (accepted_[uz(j)]) return;
        if (stamp_[uz(j)] == w.stamp) {
          if (part_[uz(j)] != label) join(label, part_[uz(j)]);
          return;
        }
        if (next_depth > depth) {
          w.cut = true;
          return;
        }
        stamp_[uz(j)] = w.stamp;
        depth_[uz(j)] = static_cast<Local>(next_depth);
        part_[uz(j)] = label;
        w.cells.push_back(j);
      });
    }
    return w;
  }

  /// A cut window holding at least half the cells still pending: its solve costs about as much
  /// as one of all of them, and a cut that proves too shallow costs both (each solve's cost grows
  /// with its cells), so such a window is widened to everything pending (no cut, no cut error).
  bool most_pending(const Window& w) const {
    return 2.0 * static_cast<double>(w.cells.size()) >= reachable_ - accepted_count_;
  }
  /// Widens `w`, searched from `sources` to depth `window`, to everything pending when it is cut
  /// and holds most of the pending cells (the first layer is never cut: it has no window).
  void widen(Window& w, const std::vector<Index>& sources, Index& window) {
    if (!w.cut || !most_pending(w)) return;
    ++st_.widened;
    window = kWhole;
    w = search(sources, kWhole);
  }

  /// The union-find root of source s of the last search (path halving).
  Local root(Local s) {
    while (joined_[uz(s)] != s) s = joined_[uz(s)] = joined_[uz(joined_[uz(s)])];
    return s;
  }
  void join(Local a, Local b) {
    a = root(a);
    b = root(b);
    if (a != b) joined_[uz(std::max(a, b))] = std::min(a, b);
  }

  /// A face of nbr_ to a goal cell (not an unknown).
  static constexpr Local kGoalFace = -2;

  /// f(j) for the neighbouring unknowns j of unknown i, one call per face.
  template <class F>
  void each_neighbour(Index i, F&& f) const {
    const Local* nb = nbr_.data() + i * 2 * dims_;
    for (int k = 0; k < 2 * dims_; ++k)
      if (nb[k] >= 0) f(Index{nb[k]});
  }

  /// The connected parts of the window `w` (found by its search), each in ascending order of
  /// its unknowns (solve_cells' order), in the order of their first source.
  std::vector<std::vector<Index>> components(const Window& w) {
    std::vector<Index> index(joined_.size(), -1);  // per root: its part
    Index parts = 0;
    for (std::size_t s = 0; s < joined_.size(); ++s) {
      const Local r = root(static_cast<Local>(s));
      if (index[uz(r)] < 0) index[uz(r)] = parts++;
    }
    std::vector<std::vector<Index>> out(uz(parts));
    auto add = [&](Index i) { out[uz(index[uz(root(part_[uz(i)]))])].push_back(i); };
    if (sweeps(w)) {
      sweep(w, add);
    } else {
      for (Index i : w.cells) add(i);
      for (auto& part : out) std::sort(part.begin(), part.end());
    }
    return out;
  }

  /// A window of at least 1/8 of the unknowns is put in order by a sweep of them all (in order,
  /// cache line by cache line), a smaller one by sorting its cells.
  bool sweeps(const Window& w) const { return 8 * w.cells.size() >= stamp_.size(); }
  /// f(i) for the cells of `w`, in ascending order, by a sweep of every unknown's stamp.
  template <class F>
  void sweep(const Window& w, F&& f) const {
    for (Index i = 0; i < static_cast<Index>(stamp_.size()); ++i)
      if (stamp_[uz(i)] == w.stamp) f(i);
  }

  /// The cells of `w` in ascending order.
  std::vector<Index> ascending(Window&& w) const {
    if (!sweeps(w)) {
      std::sort(w.cells.begin(), w.cells.end());
      return std::move(w.cells);
    }
    std::vector<Index> out;
    out.reserve(w.cells.size());
    sweep(w, [&](Index i) { out.push_back(i); });
    return out;
  }

  bool has_datum(Index i) const {
    bool datum = false;
    each_datum(i, [&](const Wide&) { datum = true; });
    return datum;
  }

  /// The Dirichlet data of unknown i: its goal faces (u = 1) and its accepted neighbours.
  template <class F>
  void each_datum(Index i, F&& f) const {
    const Local* nb = nbr_.data() + i * 2 * dims_;
    for (int k = 0; k < 2 * dims_; ++k) {
      const Local j = nb[k];
      if (j == kGoalFace)
        f(Wide{1.0, 0});
      else if (j >= 0 && accepted_[uz(j)] && !u_[uz(j)].is_zero())
        f(u_[uz(j)]);
    }
  }

  /// The largest exponent of the data of `cells`.
  std::int64_t largest_datum_exponent(const std::vector<Index>& cells) const {
    std::int64_t emax = std::numeric_limits<std::int64_t>::min();
    for (Index i : cells)
      if (has_data_[uz(i)]) each_datum(i, [&](const Wide& d) { emax = std::max(emax, d.e); });
    return emax;
  }

  /// Solves one connected part of a layer's window (its cells in ascending order, cut at
  /// `window` when the window is cut), deeper where the cut is not negligible. Accepted cells are
  /// appended to `accepted_now`. Returns the largest depth accepted.
  Index solve_part(std::vector<Index> part, Index window, const Window& w, std::vector<Index>& accepted_now) {
    std::int64_t emax = largest_datum_exponent(part);
    bool cut =
        w.cut && std::any_of(part.begin(), part.end(), [&](Index i) { return depth_[uz(i)] >= window; });
    for (;;) {
      const std::vector<Index>& cells = part;
      Eigen::VectorXd x = solve_cells(cells, emax);
      if (cut) {  // the cut's effect, from the values on its last ring
        double ring = 0.0;
        for (std::size_t k = 0; k < cells.size(); ++k)
          if (depth_[uz(cells[k])] == window) ring = std::max(ring, x[static_cast<Eigen::Index>(k)]);
        if (!(ring <= p_.accept * kCutTol)) {
          // again from this part's sources, four times as deep
          std::vector<Index> sources;
          for (Index i : part)
            if (depth_[uz(i)] == 0) sources.push_back(i);
          window = window >= kWhole / 4 ? kWhole : 4 * window;
          Window deeper = search(sources, window);
          widen(deeper, sources, window);
          cut = deeper.cut;
          part = ascending(std::move(deeper));
          emax = largest_datum_exponent(part);
          continue;
        }
      }
      Index deepest = 0;
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const double v = x[static_cast<Eigen::Index>(k)];
        const Index i = cells[k];
        Wide wv = Wide::from_double(std::isfinite(v) ? std::max(v, 0.0) : 0.0);
        if (!wv.is_zero()) wv.e += emax;
        if (v >= p_.accept && std::isfinite(v)) {
          u_[uz(i)] = wv;
          accepted_[uz(i)] = 1;
          if (!wv.is_zero()) each_neighbour(i, [&](Index j) { has_data_[uz(j)] = 1; });
          accepted_now.push_back(i);
          deepest = std::max(deepest, Index{depth_[uz(i)]});
        } else {
          warm_[uz(i)] = wv;  // the start of the next layer's solve
        }
      }
      return deepest;
    }
  }

  /// Solves the equations of `cells` (unknowns in ascending order, the order of the result)
  /// with every other unknown held at its accepted value (0 if none), in the bounding box of
  /// the cells and in units of 2^emax.
  Eigen::VectorXd solve_cells(const std::vector<Index>& cells, std::int64_t emax) {
    const int dims = shape_.dims();
    std::array<Index, kMaxDims> lo{}, hi{};
    lo.fill(std::numeric_limits<Index>::max());
    hi.fill(-1);
    for (Index i : cells) {
      const Local* x = xyz_.data() + i * dims;
      for (int a = 0; a < dims; ++a) {
        lo[uz(a)] = std::min(lo[uz(a)], Index{x[a]});
        hi[uz(a)] = std::max(hi[uz(a)], Index{x[a]});
      }
    }
    // periodic axes stay periodic where the box spans them (only then can a link wrap)
    std::vector<Index> extents(uz(dims));
    std::vector<bool> periodic(uz(dims));
    for (int a = 0; a < dims; ++a) {
      extents[uz(a)] = hi[uz(a)] - lo[uz(a)] + 1;
      periodic[uz(a)] = shape_.periodic(a) && extents[uz(a)] == shape_.extent(a);
    }
    LaplaceSystem& sub = sub_;  // its vectors keep their capacity from one solve to the next
    sub.shape = GridShape(extents, periodic);
    const auto n = static_cast<Index>(cells.size());
    sub.unknown_of_cell.assign(uz(sub.shape.size()), -1);
    sub.cell_of_unknown.resize(uz(n));
    sub.diagonal.resize(uz(n));
    sub.b.resize(n);
    // The unknowns in cell order (laplace_system.h): the cells are in ascending order of their
    // unknowns, which is the order of their cells in the grid and so in the box.
    Index k = 0;
    for (; k < n; ++k) {
      const Local* xc = xyz_.data() + cells[uz(k)] * dims;
      Index sc = 0;
      for (int a = 0; a < dims; ++a) sc += (Index{xc[a]} - lo[uz(a)]) * sub.shape.stride(a);
      sub.unknown_of_cell[uz(sc)] = k;
      sub.cell_of_unknown[uz(k)] = sc;
    }
    // Warm start: a cell's value from the solve before, in this solve's units. Below that
    // solve's acceptance it still carries several correct digits near the top of this layer.
    Eigen::VectorXd x(n);
    for (k = 0; k < n; ++k) {
      const Index i = cells[uz(k)];
      sub.diagonal[uz(k)] = sys_.diagonal[uz(i)];
      double bk = 0.0;
      if (has_data_[uz(i)]) each_datum(i, [&](const Wide& w) { bk += w.scaled(emax); });
      sub.b[k] = bk;
      // a start far above the data (a value from a much earlier, coarser scale) is no start
      const double start = warm_[uz(i)].scaled(emax);
      x[k] = start <= 2.0 * kMaxDims ? start : 0.0;
    }
    const SolveReport rep = solver_->solve(sub, x);
    ++st_.solves;
    work_ += static_cast<double>(sub.shape.size()) + kSolveCost;
    st_.iterations += rep.iterations;
    st_.cells_solved += sub.shape.size();
    if (!rep && !(rep.status == SolveStatus::Stagnated && rep.residual <= kStallOk))
      throw Error("wide field: a layer's multigrid solve failed (" + rep.reason + ")");
    st_.worst_residual = std::max(st_.worst_residual, rep.residual);
    return x;
  }

  std::uint32_t next_stamp() { return ++stamp_count_; }

  /// WideMultigridParams::max_work: past the limit, the layers go on only while the work per
  /// accepted cell so far, over every cell a goal reaches, stays within twice the limit (a field
  /// that is nearly done is finished; a maze's layers, whose rate is several times the limit,
  /// stop at once).
  bool gives_up(Index unknowns) const {
    const double limit = p_.max_work * static_cast<double>(unknowns);
    if (!(work_ > limit)) return false;
    if (work_ > 2.0 * limit) return true;
    return work_ * reachable_ > 2.0 * limit * std::max(accepted_count_, 1.0);
  }

  const Grid& grid_;
  const GridShape& shape_;
  WideMultigridParams p_;
  WideMultigridStats& st_;
  std::unique_ptr<MultigridSolver> solver_;
  LaplaceSystem sys_;
  LaplaceSystem sub_;  ///< the system of the last part solved (solve_cells)
  std::vector<Wide> u_;
  std::vector<Wide> warm_;  ///< a pending cell's value from the last solve (the next one's start)
  std::vector<char> accepted_;
  /// per unknown: it has a datum (a goal face or an accepted neighbour with u > 0; each_datum),
  /// set when the datum appears, so that the unknowns without one skip each_datum
  std::vector<char> has_data_;
  std::vector<std::uint32_t> stamp_;  ///< per unknown: the last search that marked it
  std::uint32_t stamp_count_ = 0;
  std::vector<Local> depth_;
  std::vector<Local> part_;    ///< per unknown of the last search's window: the source it came from
  std::vector<Local> joined_;  ///< the last search's sources: union-find parents
  int dims_ = 0;
  std::vector<Local> nbr_;       ///< per unknown: its 2n faces (unknown, kGoalFace or -1)
  std::vector<Local> xyz_;       ///< per unknown: its coordinates
  double work_ = 0.0;            ///< bounding-box cells solved so far
  double reachable_ = 0.0;       ///< unknowns a goal reaches (the first layer's window)
  double accepted_count_ = 0.0;  ///< unknowns accepted so far
};

}  // namespace

WideField solve_wide_multigrid(const Grid& grid, WideMultigridStats* stats,
                               const WideMultigridParams& params) {
  if (!(params.tol > 0.0) || !(params.accept > 0.0 && params.accept <= 1.0 / (2 * kMaxDims)) ||
      params.max_layers < 0)
    throw InputError("wide field: tol must be > 0, accept in (0, 1/16] and max_layers >= 0");
  const auto t0 = SteadyClock::now();
  WideMultigridStats st;
  LayeredSolve solve(grid, params, st);
  WideField f = solve.run();
  st.seconds = seconds_since(t0);
  if (stats != nullptr) *stats = st;
  return f;
}

}  // namespace hfgrid
