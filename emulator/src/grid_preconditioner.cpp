#include "grid_preconditioner.h"

#include <algorithm>
#include <cmath>

#include "hfgrid/core/error.h"

namespace hfgrid::emulator::detail {

namespace {
std::size_t uz(Index i) { return static_cast<std::size_t>(i); }
constexpr Index kCoarsestCells = 512;

void make_neighbours(const GridShape& s, int dirs, std::vector<Index>& nbr) {
  nbr.assign(uz(s.size() * dirs), -1);
  for (Index i = 0; i < s.size(); ++i)
    for (int a = 0; a < s.dims(); ++a)
      for (int d = 0; d < 2; ++d) {
        const Index j = s.neighbor(i, a, d == 0 ? +1 : -1);
        nbr[uz(i * dirs + 2 * a + d)] = j;  // -1 (none) and i (self) are fixed up by the caller
      }
}
}  // namespace

void GridPreconditioner::build(const Network& net, const std::vector<double>& g, bool /*symmetric*/) {
  lv_.clear();
  const GridShape& shape = net.shape();
  const int dirs = 2 * shape.dims();
  Level f;
  f.shape = shape;
  f.dirs = dirs;
  make_neighbours(shape, dirs, f.nbr);
  const Index cells = shape.size();
  f.w.assign(uz(cells * dirs), 0.0);
  f.clamp.assign(uz(cells), 0.0);
  f.mass.assign(uz(cells), 0.0);
  cell_of_state_.resize(uz(net.states()));
  state_of_cell_ = net.state_of_cell();
  const auto& cp = net.col_ptr();
  const auto& ri = net.row_idx();
  for (Index s = 0; s < net.states(); ++s) {
    const Index c = net.cell_of_state(s);
    cell_of_state_[uz(s)] = c;
    f.mass[uz(c)] = 1.0;
    double diag = 0.0, off = 0.0;
    for (std::int64_t k = cp[uz(s)]; k < cp[uz(s) + 1]; ++k) {
      const Index r = ri[uz(k)];
      if (r == s) {
        diag = g[uz(k)];
        continue;
      }
      // The entry couples cell c and cell_of_state(r): find the direction(s) that reach it.
      const Index rc = net.cell_of_state(r);
      int hits = 0;
      for (int d = 0; d < dirs; ++d) hits += f.nbr[uz(c * dirs + d)] == rc;
      const double w = std::max(0.0, -g[uz(k)]);
      for (int d = 0; d < dirs; ++d)
        if (f.nbr[uz(c * dirs + d)] == rc) f.w[uz(c * dirs + d)] = w / hits;
      off += w;
    }
    f.clamp[uz(c)] = std::max(0.0, diag - off);
  }
  // Links to cells that are not state nodes carry nothing (those cells stay at 0).
  for (Index c = 0; c < cells; ++c)
    for (int d = 0; d < dirs; ++d) {
      const Index j = f.nbr[uz(c * dirs + d)];
      if (j < 0 || f.mass[uz(c)] == 0.0 || f.mass[uz(j)] == 0.0) f.w[uz(c * dirs + d)] = 0.0;
    }
  finish_level(f);
  lv_.push_back(std::move(f));
  while (lv_.back().shape.size() > kCoarsestCells) {
    Level c;
    coarsen(lv_.back(), c);
    if (c.shape.size() == lv_.back().shape.size()) break;
    finish_level(c);
    lv_.push_back(std::move(c));
  }
  for (auto& l : lv_) {
    l.diag.assign(uz(l.shape.size()), 1.0);
    l.x.assign(uz(l.shape.size()), 0.0);
    l.b.assign(uz(l.shape.size()), 0.0);
    l.r.assign(uz(l.shape.size()), 0.0);
  }
}

void GridPreconditioner::finish_level(Level& l) {
  // Missing neighbours (-1) and self-loops point at the cell itself with weight 0, so the
  // kernels need no branch.
  for (Index i = 0; i < l.shape.size(); ++i)
    for (int d = 0; d < l.dirs; ++d) {
      Index& j = l.nbr[uz(i * l.dirs + d)];
      if (j < 0 || j == i) {
        j = i;
        l.w[uz(i * l.dirs + d)] = 0.0;
      }
    }
}

void GridPreconditioner::coarsen(const Level& f, Level& c) {
  std::vector<Index> ext;
  for (int a = 0; a < f.shape.dims(); ++a) ext.push_back((f.shape.extent(a) + 1) / 2);
  c.shape = GridShape(ext, f.shape.periodic_axes());
  c.dirs = f.dirs;
  make_neighbours(c.shape, c.dirs, c.nbr);
  const Index cc = c.shape.size();
  c.w.assign(uz(cc * c.dirs), 0.0);
  c.clamp.assign(uz(cc), 0.0);
  c.mass.assign(uz(cc), 0.0);
  Level& fm = const_cast<Level&>(f);
  fm.parent.resize(uz(f.shape.size()));
  for (Index i = 0; i < f.shape.size(); ++i) {
    const Coord x = f.shape.coord(i);
    Coord p(x.size());
    for (std::size_t a = 0; a < x.size(); ++a) p[a] = x[a] / 2;
    fm.parent[uz(i)] = c.shape.index(p);
  }
  for (Index i = 0; i < f.shape.size(); ++i) {
    const Index pi = f.parent[uz(i)];
    c.clamp[uz(pi)] += f.clamp[uz(i)];
    c.mass[uz(pi)] += f.mass[uz(i)];
    for (int d = 0; d < f.dirs; ++d) {
      const double w = f.w[uz(i * f.dirs + d)];
      if (w == 0.0) continue;
      const Index pj = f.parent[uz(f.nbr[uz(i * f.dirs + d)])];  // w > 0: a real neighbour
      if (pj == pi) continue;                                    // inside one box
      if (c.nbr[uz(pi * c.dirs + d)] == pj) {  // (coarse nbr not yet fixed up: -1 never equals pj)
        c.w[uz(pi * c.dirs + d)] += w;
      } else {  // the other direction reaches it (a periodic coarse axis of extent 2)
        c.w[uz(pi * c.dirs + (d ^ 1))] += w;
      }
    }
  }
}

void GridPreconditioner::setup(double alpha, double mass_scale) {
  alpha_ = alpha;
  for (auto& l : lv_) {
    for (Index i = 0; i < l.shape.size(); ++i) {
      double s = l.clamp[uz(i)];
      for (int d = 0; d < l.dirs; ++d) s += l.w[uz(i * l.dirs + d)];
      const double dg = mass_scale * l.mass[uz(i)] + alpha * s;
      l.diag[uz(i)] = dg > 0.0 ? dg : 1.0;
    }
  }
  Level& c = lv_.back();
  const Index n = c.shape.size();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (Index i = 0; i < n; ++i) {
    m(i, i) = c.diag[uz(i)];
    for (int d = 0; d < c.dirs; ++d) {
      const Index j = c.nbr[uz(i * c.dirs + d)];
      if (j != i) m(i, j) -= alpha * c.w[uz(i * c.dirs + d)];
    }
  }
  m = 0.5 * (m + m.transpose()).eval();
  coarsest_.compute(m);
  if (coarsest_.info() != Eigen::Success)
    throw Error("multigrid preconditioner: coarsest level is not positive definite");
}

void GridPreconditioner::smooth(Level& l, bool forward) {
  const Index n = l.shape.size();
  const int dirs = l.dirs;
  const double a = alpha_;
  auto relax = [&](Index i) {
    double s = l.b[uz(i)];
    const Index* nb = &l.nbr[uz(i * dirs)];
    const double* w = &l.w[uz(i * dirs)];
    double t = 0.0;
    for (int d = 0; d < dirs; ++d) t += w[d] * l.x[uz(nb[d])];
    l.x[uz(i)] = (s + a * t) / l.diag[uz(i)];
  };
  if (forward)
    for (Index i = 0; i < n; ++i) relax(i);
  else
    for (Index i = n - 1; i >= 0; --i) relax(i);
}

void GridPreconditioner::residual(Level& l) {
  const Index n = l.shape.size();
  const int dirs = l.dirs;
  for (Index i = 0; i < n; ++i) {
    double s = l.diag[uz(i)] * l.x[uz(i)];
    const Index* nb = &l.nbr[uz(i * dirs)];
    const double* w = &l.w[uz(i * dirs)];
    double t = 0.0;
    for (int d = 0; d < dirs; ++d) t += w[d] * l.x[uz(nb[d])];
    l.r[uz(i)] = l.b[uz(i)] - (s - alpha_ * t);
  }
}

void GridPreconditioner::vcycle(std::size_t k) {
  Level& l = lv_[k];
  if (k + 1 == lv_.size()) {
    const Index n = l.shape.size();
    const Eigen::VectorXd x = coarsest_.solve(Eigen::Map<const Eigen::VectorXd>(l.b.data(), n));
    std::copy(x.data(), x.data() + n, l.x.begin());
    return;
  }
  std::fill(l.x.begin(), l.x.end(), 0.0);
  smooth(l, true);  // forward Gauss-Seidel before, backward after: a symmetric cycle
  residual(l);
  Level& c = lv_[k + 1];
  std::fill(c.b.begin(), c.b.end(), 0.0);
  for (Index i = 0; i < l.shape.size(); ++i) c.b[uz(l.parent[uz(i)])] += l.r[uz(i)];
  vcycle(k + 1);
  // Energy-minimising scale of the coarse correction e = P x_c: s = (x_c . b_c) / (x_c . A_c x_c).
  double num = 0.0, den = 0.0;
  {
    const Index n = c.shape.size();
    for (Index i = 0; i < n; ++i) {
      double ax = c.diag[uz(i)] * c.x[uz(i)];
      for (int d = 0; d < c.dirs; ++d) {
        ax -= alpha_ * c.w[uz(i * c.dirs + d)] * c.x[uz(c.nbr[uz(i * c.dirs + d)])];
      }
      num += c.x[uz(i)] * c.b[uz(i)];
      den += c.x[uz(i)] * ax;
    }
  }
  const double s = den > 0.0 ? std::clamp(num / den, 0.0, 3.0) : 1.0;
  for (Index i = 0; i < l.shape.size(); ++i) l.x[uz(i)] += s * c.x[uz(l.parent[uz(i)])];
  smooth(l, false);
}

void GridPreconditioner::apply_operator(const double* x, double* y) const {
  const Level& l = lv_.front();
  for (std::size_t s = 0; s < cell_of_state_.size(); ++s) {
    const Index i = cell_of_state_[s];
    const Index* nb = &l.nbr[uz(i * l.dirs)];
    const double* w = &l.w[uz(i * l.dirs)];
    double t = 0.0;
    for (int d = 0; d < l.dirs; ++d) {
      const Index sj = state_of_cell_[uz(nb[d])];
      if (sj >= 0) t += w[d] * x[sj];
    }
    y[s] = l.diag[uz(i)] * x[s] - alpha_ * t;
  }
}

int GridPreconditioner::solve(const double* b, double* x, double rel_tol, int max_iter) {
  // Flexible CG (Notay 2000, SIAM J. Sci. Comput. 22, FCG(1)) with the V-cycle, from x = 0.
  const std::size_t n = cell_of_state_.size();
  std::vector<double> r(b, b + n), z(n), p(n), q(n), r_old(n);
  std::fill(x, x + n, 0.0);
  auto dot = [&](const std::vector<double>& u, const std::vector<double>& v) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += u[i] * v[i];
    return s;
  };
  const double bnorm = std::sqrt(dot(r, r));
  if (bnorm == 0.0) return 0;
  double rz_old = 0.0;
  for (int it = 1; it <= max_iter; ++it) {
    apply(r.data(), z.data());
    const double rz = dot(r, z);
    if (it == 1) {
      p = z;
    } else {
      double zdr = 0.0;
      for (std::size_t i = 0; i < n; ++i) zdr += z[i] * (r[i] - r_old[i]);
      const double beta = zdr / rz_old;
      for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
    apply_operator(p.data(), q.data());
    const double a = rz / dot(p, q);
    r_old = r;
    for (std::size_t i = 0; i < n; ++i) x[i] += a * p[i], r[i] -= a * q[i];
    rz_old = rz;
    if (std::sqrt(dot(r, r)) <= rel_tol * bnorm) return it;
  }
  return -1;
}

void GridPreconditioner::apply(const double* r, double* z) {
  Level& f = lv_.front();
  std::fill(f.b.begin(), f.b.end(), 0.0);
  for (std::size_t s = 0; s < cell_of_state_.size(); ++s) f.b[uz(cell_of_state_[s])] = r[s];
  vcycle(0);
  for (std::size_t s = 0; s < cell_of_state_.size(); ++s) z[s] = f.x[uz(cell_of_state_[s])];
}

}  // namespace hfgrid::emulator::detail
