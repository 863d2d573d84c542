#include "hfgrid/chip/react_field.h"

#include <algorithm>
#include <cmath>

#include "hfgrid/chip/array_map.h"
#include "hfgrid/chip/settle.h"
#include "hfgrid/core/error.h"
#include "hfgrid/planner/planning_field.h"

namespace hfgrid {

namespace {

std::size_t uz(Index i) { return static_cast<std::size_t>(i); }

/// The read-out field of the chip (chip/react_field.h).
class ChipReactField final : public ReactField {
 public:
  ChipReactField(ChipFieldSource& source, const Grid& model, const ReactChipParams& params,
                 ReactChipStats* stats)
      : source_(source), driver_(source.driver()), params_(params), stats_(stats ? stats : &own_stats_) {
    const ChipInfo& info = driver_.info();
    check_fits_array(model, info.width, info.height, "--backend chip");
    if (params_.obstacle != CellKind::DirichletObstacle && params_.obstacle != CellKind::NeumannObstacle)
      throw InputError("--chip-bc: the chip's obstacles are Dirichlet or Neumann cells");
    if (params_.obstacle == CellKind::NeumannObstacle && !info.neumann)
      throw InputError("--chip-bc neumann: this chip has no Neumann cells (CAPS_FEATURES.NEUMANN = 0)");
    if (params_.window < 1) throw InputError("--chip-window: must be >= 1");
    map_w_ = static_cast<unsigned>(model.shape().extent(0));
    map_h_ = static_cast<unsigned>(model.shape().extent(1));
    codes_.assign(uz(model.size()), info.top_code());
    program(model);
    stats_->initial_bound_cycles = target_cycles_;
    settle_up_to(target_cycles_);
    read_all(model);
  }

  void remodel(const Grid& model) override {
    program(model);
    ++stats_->remodels;
    base_stale_ = true;
    rebuild(model);  // the sensed cells are blocked now
  }

  void relax(const Grid& model, std::span<const double> p) override {
    if (since_change_ >= target_cycles_) return;  // settled: the array holds its DC point
    const std::uint64_t left = target_cycles_ - since_change_;
    settle_up_to(params_.step_cycles ? std::min(params_.step_cycles, left) : left);
    if (since_change_ >= target_cycles_)
      read_all(model);
    else
      read_window(model, p);
  }

  bool direction(const Grid& model, std::span<const double> p, std::span<double> dir,
                 bool& fallback) override {
    fallback = false;
    if (resolves(model, p) && live_.direction(p, dir) == DirectionStatus::Ok) return true;
    fallback = true;
    return fallback_direction(model, p, dir);
  }

  /// The host's wide field of the model with Dirichlet obstacles, the complete one (a Neumann
  /// wide field needs plateau escapes in dead ends, docs/planner.md), whichever condition the
  /// chip's obstacles have.
  bool fallback_direction(const Grid& model, std::span<const double> p, std::span<double> dir) override {
    if (base_stale_) {
      base_ = PlanningField::compute(model, BoundaryMix::Dirichlet, 1.0);
      base_stale_ = false;
    }
    return base_.direction(p, dir) == DirectionStatus::Ok;
  }

  std::vector<double> cell_values(const Grid& /*model*/) override { return u_; }
  double cell_value(const Grid& /*model*/, Index cell) override { return u_[uz(cell)]; }

  std::vector<double> frame_values(const Grid& model) override {
    if (since_change_ < target_cycles_) read_all(model);  // a frame shows the whole array now
    return cell_values(model);
  }

 private:
  BoundaryMix mix() const {
    return params_.obstacle == CellKind::NeumannObstacle ? BoundaryMix::Neumann : BoundaryMix::Dirichlet;
  }
  Grid model_kind(const Grid& model) const {
    Grid g = model;
    g.set_obstacle_kind(params_.obstacle);
    return g;
  }

  /// Writes the changed CELL_DATA words of `model` and sets the settle target to its bound.
  void program(const Grid& model) {
    const ChipInfo& info = driver_.info();
    const std::vector<CellKind> cells = place_on_array(model_kind(model), info.width, info.height);
    const ChipFieldParams& fp = source_.params();
    target_cycles_ = fp.settle_cycles ? fp.settle_cycles
                                      : settle_cycles_for(settle_bound(cells, info.width, info.height,
                                                                       fp.spec, info.adc_bits, fp.error_lsb),
                                                          0, fp.settle_margin);
    stats_->words_written += driver_.program(cells);
    since_change_ = 0;
  }

  void settle_up_to(std::uint64_t cycles) {
    if (cycles == 0) return;
    const std::uint64_t run = driver_.settle(cycles);
    since_change_ += run;
    stats_->settle_cycles += run;
    ++stats_->settles;
  }

  void read_all(const Grid& model) {
    codes_ = driver_.burst(0, 0, map_w_ - 1, map_h_ - 1);
    stats_->conversions += codes_.size();
    ++stats_->full_reads;
    rebuild(model);
  }

  void read_window(const Grid& model, std::span<const double> p) {
    const auto clampi = [](double v, Index lo, Index hi) {
      return std::clamp(static_cast<Index>(std::floor(v)), lo, hi);
    };
    const Index w = params_.window, mw = map_w_, mh = map_h_;
    const Index x0 = clampi(p[0] - static_cast<double>(w) + 1.0, 0, mw - 1);
    const Index x1 = clampi(p[0] + static_cast<double>(w), 0, mw - 1);
    const Index y0 = clampi(p[1] - static_cast<double>(w) + 1.0, 0, mh - 1);
    const Index y1 = clampi(p[1] + static_cast<double>(w), 0, mh - 1);
    const std::vector<std::uint32_t> c = driver_.burst(static_cast<unsigned>(x0), static_cast<unsigned>(y0),
                                                       static_cast<unsigned>(x1), static_cast<unsigned>(y1));
    std::size_t k = 0;
    for (Index y = y0; y <= y1; ++y)
      for (Index x = x0; x <= x1; ++x) codes_[uz(x + mw * y)] = c[k++];
    stats_->conversions += c.size();
    ++stats_->window_reads;
    rebuild(model);
  }

  /// The field of the codes read so far on `model`: the planner's field, and u per cell for
  /// cell_values().
  void rebuild(const Grid& model) {
    std::vector<Wide> u = ChipFieldSource::codes_to_u(model, codes_, driver_.info().adc_bits);
    u_.resize(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) u_[i] = u[i].to_double();
    live_ = PlanningField::from_values(model, std::move(u), params_.obstacle == CellKind::NeumannObstacle);
  }

  /// Does the read-out field say something at p: every free corner of the interpolation cell is
  /// the goal or below the top code (1 - phi at least one LSB there), and the free corners do not
  /// all read the same code? A corner at the top code makes the cell the rim of the saturated
  /// region, where the quantised field points back into the plateau of the code below the top
  /// (measured on Fig. 8 with Dirichlet obstacles: a limit cycle between that pull and the
  /// fallback), so the rim goes to the fallback as well. Two or more free corners at one code are
  /// a read-out plateau: the interpolated gradient there comes only from the blocked corners and
  /// points across the plateau and back (measured on the seeded family's episode 44 with ideal
  /// clamps: two cells at one code between a wall and the map's edge, a limit cycle of 20 000
  /// steps), so a plateau goes to the fallback too.
  bool resolves(const Grid& model, std::span<const double> p) const {
    const std::uint32_t top = driver_.info().top_code();
    const Index fx = static_cast<Index>(std::floor(p[0])), fy = static_cast<Index>(std::floor(p[1]));
    int free_corners = 0;
    bool goal = false, distinct = false;
    std::uint32_t first = 0;
    for (Index y = fy; y <= fy + 1; ++y)
      for (Index x = fx; x <= fx + 1; ++x) {
        if (x < 0 || y < 0 || x >= static_cast<Index>(map_w_) || y >= static_cast<Index>(map_h_)) continue;
        const Index c = x + static_cast<Index>(map_w_) * y;
        if (is_blocked(model[c])) continue;
        const std::uint32_t code = codes_[uz(c)];
        if (model[c] == CellKind::Goal)
          goal = true;
        else if (code >= top)
          return false;
        if (free_corners++ == 0)
          first = code;
        else if (code != first)
          distinct = true;
      }
    return free_corners > 0 && (goal || distinct || free_corners == 1);
  }

  ChipFieldSource& source_;
  ChipDriver& driver_;
  ReactChipParams params_;
  ReactChipStats own_stats_;
  ReactChipStats* stats_;
  unsigned map_w_ = 0, map_h_ = 0;
  std::vector<std::uint32_t> codes_;  ///< last code read per map cell (x fastest)
  std::vector<double> u_;             ///< u = 1 - phi of codes_ on the present model
  std::uint64_t target_cycles_ = 0;   ///< settle cycles the present model needs (the host's bound)
  std::uint64_t since_change_ = 0;    ///< settle cycles run since the last model change
  PlanningField live_, base_;
  bool base_stale_ = true;
};

}  // namespace

ReactFieldFactory chip_react_field(ChipFieldSource& source, ReactChipParams params, ReactChipStats* stats) {
  return [&source, params, stats](const Grid& model, const ReactParams&) -> std::unique_ptr<ReactField> {
    return std::make_unique<ChipReactField>(source, model, params, stats);
  };
}

}  // namespace hfgrid
