// The analog emulator: the RC network of network.h integrated in time with SUNDIALS CVODE
// (BDF) and the KLU sparse direct solver, or, for large arrays, a Krylov solver (PCG for the
// linear model, flexible GMRES for the MOSFET model) preconditioned by an aggregation multigrid
// W-cycle on the grid (src/grid_preconditioner.h).
// docs/analog-model.md describes the model.
//
// The state is the voltage of every state node (network.h); ideally clamped cells are eliminated.
// The API is the one a co-simulation needs: advance to a time, reconfigure mid-run with the node
// voltages preserved, query voltages, sample them with kT/C noise; advancing a settled array
// with nothing changed costs next to nothing (the array is quiescent).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/emulator/network.h"
#include "hfgrid/emulator/process.h"

namespace hfgrid::emulator {

/// What a settle run did. Times are absolute simulation times in seconds.
struct SettleResult {
  bool settled = false;          ///< max |v - v_DC| <= tol from settling_time_s on (certified)
  double settling_time_s = 0.0;  ///< the first time after which max |v - v_DC| stays <= tol
  double t_start_s = 0.0;        ///< the time the run started
  double t_end_s = 0.0;          ///< the time the run stopped (certificate reached, or t_max)
  long steps = 0;                ///< CVODE steps of this run
  double wall_s = 0.0;           ///< wall time of this run, seconds
  double max_error_volt = 0.0;   ///< max |v - v_DC| at t_end_s
};

/// Integrator counters since construction.
struct EmulatorStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, lin_setups = 0, lin_iters = 0, reinits = 0;
  double dc_s = 0.0;  ///< wall time spent in DC operating points, seconds
};

class Emulator {
 public:
  /// Builds the network of `grid` (goals placed, obstacles of the kinds they should have) and
  /// the integrator at t = 0 with every unclamped node at params.init_volt. Throws InputError on
  /// invalid parameters.
  Emulator(const Grid& grid, const EmulatorParams& params);
  ~Emulator();
  Emulator(Emulator&&) noexcept;
  Emulator& operator=(Emulator&&) noexcept;
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  double time_s() const;
  /// Integrates to t_s >= time_s(). Throws InputError for t_s < time_s(); hfgrid::Error when the
  /// integrator fails.
  void advance_to(double t_s);
  /// Integrates until max |v - v_DC| stays <= tol_volt (see SettleResult) or until t_max_s.
  /// `on_step(t_s, max_error_volt)` is called after every integrator step (progress reports).
  SettleResult run_until_settled(double tol_volt, double t_max_s,
                                 const std::function<void(double, double)>& on_step = {});

  /// Cells change kind (same shape): the network is rebuilt and the integrator re-initialised at
  /// the present time with every node voltage preserved (a node that becomes ideally clamped
  /// jumps to its clamp). Throws InputError on a shape change.
  void reconfigure(const Grid& grid);
  /// New gate voltage of every on channel (a gate DAC change); voltages preserved.
  void set_gate_voltage(double v_gate_volt);
  /// New clamp voltage V_high (the clamp DAC); voltages preserved.
  void set_v_high(double v_high_volt);

  /// Node voltages of every cell at time_s() (ideally clamped cells at their clamp), volts.
  std::vector<double> voltages() const;
  double voltage(Index cell) const;
  /// Node voltages with kT/C noise at the sample instant: v + N(0, k T / C) per node, drawn
  /// from `seed` and the sample counter (a new draw every call). Ideal clamps carry no noise.
  std::vector<double> sample(std::uint64_t seed);
  /// The DC operating point of the present network (per cell, volts): the settled voltages.
  const std::vector<double>& dc_voltages();
  /// max over cells of |v - v_DC| now, volts.
  double max_error_to_dc();
  /// True when the array sits at its DC point (within a tenth of atol_volt) and nothing changed:
  /// advance_to() then only moves the clock.
  bool quiescent() const;

  const Network& network() const;
  const EmulatorParams& params() const;
  /// "klu" or "krylov" (PCG / flexible GMRES + multigrid W-cycle).
  const char* linear_solver_name() const;
  EmulatorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The DC operating point of a network with the given present state voltages (which fix the
/// charge of floating components): Newton with KLU (damped, with voltage limiting; pseudo-transient
/// continuation when Newton fails) for the MOSFET model, one direct solve (KLU, or the core's multigrid from
/// 4096 nodes) for the linear one. Returns per-state voltages. Throws hfgrid::Error when Newton fails.
std::vector<double> dc_operating_point(const Network& net, const std::vector<double>& v_state_volt,
                                       int* iterations = nullptr);

}  // namespace hfgrid::emulator
