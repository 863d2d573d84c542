// One sweep run: build the array, settle it to half an LSB, read it out through an ideal B-bit
// ADC (kT/C noise included), and measure settling, resolution and descent validity.
//
// The ADC is the ideal quantiser of the chip's SAR converter with V_high as full scale:
// code = floor(V / V_high * 2^B) clipped to [0, 2^B - 1] (docs/chip.md, "ADC"; Razavi 1995 §6.4).
// Validity follows the chip's descent step unit (docs/chip.md, "Descent step unit"): from a cell,
// go to the enterable neighbour (Free or Goal, inside the array) of lowest code, strictly lower
// than the centre's, ties to the lowest linear index; a cell is valid when this walk reaches a
// goal. The cells that count are the Free cells BFS-reachable from a goal (4-neighbourhood).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hfgrid/core/grid.h"
#include "hfgrid/sweep/sweep_config.h"

namespace hfgrid::sweep {

struct RunResult {
  std::string status = "ok";   ///< "ok", "not_settled", or "error: <message>"
  bool settled = false;        ///< every settle of the run reached its tolerance before t_max_s
  double settle_tol_volt = 0;  ///< V_high / 2^(B+1): half an LSB
  double settling_time_s = 0;  ///< to half an LSB (Mixed: Dirichlet + Neumann settles, in sequence)
  long steps = 0;              ///< CVODE steps (summed over the run's settles)
  double r_on_ohm = 0;         ///< nominal channel resistance at the run's gate voltage
  double tau1_theory_s = 0;    ///< slowest mode of the empty n x n grid inside its ring
  double settle_theory_s = 0;  ///< tau1 ln(a11 m^2 V_high / eps) for the empty grid from 0 V
  double lsb_volt = 0;         ///< V_high / 2^B
  Index free_cells = 0, reachable_cells = 0, valid_cells = 0, stuck_cells = 0;
  double validity_percent = -1;  ///< -1 without a goal
  double min_drop_volt = 0;      ///< min over reachable cells of the max drop to a neighbour (DC field)
  double min_drop_lsb = 0;
  double drop_p10_volt = 0;  ///< 10th percentile over reachable cells of that max drop (DC field)
  long rounds = 0;           ///< complete runs: rounds of the goal expansion (one settle each)
  double chip_time_s = 0;    ///< complete runs: programming, settles and read-outs, clock time
  double wall_s = 0;
};

/// Runs one configuration. Integrator failures become status "error: ..." (never an exception).
RunResult execute_run(const RunSpec& run, const SweepSettings& settings);

/// Runs that differ only in adc_bits, on one array: it settles to the loosest tolerance first,
/// is read out, then continues to the next (the trajectory, hence every settling time and step
/// count, is that of a separate run, because max |v - v_DC| is checked to be above the next
/// tolerance when its stage starts; a stage where it is not is run on a fresh array). The kT/C
/// draws are the 1st, 2nd, ... sample of the array. Results in the order of `runs`.
/// `wall_s` of each result is the group's wall time up to the end of that run's stage.
std::vector<RunResult> execute_runs(const std::vector<RunSpec>& runs, const SweepSettings& settings);
/// The settles of a run's field: one for Dirichlet or Neumann; for mixed, Dirichlet (weight k)
/// then Neumann (weight 1 - k), their read-out codes summed with these weights (eq. (9) of
/// Connolly & Grupen 1993).
struct FieldPart {
  CellKind obstacle;
  double weight;
};
std::vector<FieldPart> field_parts(const RunSpec& run);

/// The columns a run knows before it settles: R_on at the run's gate voltage, the LSB and the
/// settling tolerance, the empty-grid theory; settled = true, status ok.
RunResult nominal_result(const RunSpec& run, const SweepSettings& settings);
/// The read-out's measurements into `r`: validity of the descent on `codes` (per cell of `topo`,
/// the run's grid), the smallest drops of the DC field `v_dc`, free cells; status not_settled
/// when !r.settled. Shared by the ideal path and the co-simulated chip (adc = cosim).
void measure_readout(const RunSpec& run, const Grid& topo, const std::vector<double>& codes,
                     const std::vector<double>& v_dc, RunResult& r);
/// The seed of the run's kT/C draws (settings.noise_seed mixed with the run's canonical text).
std::uint64_t readout_noise_seed(const RunSpec& run, const SweepSettings& settings);

/// The key that groups runs for execute_runs: the hash of the canonical text with adc_bits left out.
std::string bits_group_key(const RunSpec& run, const SweepSettings& settings);

/// The run's grid: its map with obstacles of the kind `obstacle` and the goal placed.
Grid run_grid(const RunSpec& run, CellKind obstacle);

/// tau_1 = R C / (8 sin^2(pi / (2 (N + 1)))): the slowest mode of the 5-point RC grid with the
/// ring clamped (the heat equation's eigenvalue 4 (sin^2(pi/2(N+1)) * 2) / RC; Strang,
/// "Introduction to Applied Mathematics" 1986, §5.4 for the eigenvalues of the discrete Laplacian).
double tau1_theory_s(Index n, double r_ohm, double c_farad);
/// The settling time of that grid from 0 V to eps: tau_1 ln(a11 m^2 V_high / eps), with the mode
/// constant from the initial condition's projection, a11 = (2 / (N+1))^2 cot^2(pi / 2(N+1)),
/// m = max_x sin(pi x / (N+1)) (the derivation of testbench/unit/test_emulator.cpp).
double settle_theory_s(Index n, double r_ohm, double c_farad, double v_high_volt, double eps_volt);

/// The ideal B-bit ADC: floor(v / v_high 2^B) clipped to [0, 2^B - 1], per cell.
std::vector<double> quantise(const std::vector<double>& v_volt, double v_high_volt, int bits);

/// Free cells 4-connected to a goal (1), others 0.
std::vector<char> reachable_from_goals(const Grid& grid);

struct DescentValidity {
  Index reachable = 0;  ///< Free cells reachable from a goal
  Index valid = 0;      ///< of those, cells whose descent reaches a goal
  Index stuck = 0;      ///< of those, cells whose descent stops at a cell with no lower neighbour
  double percent = -1;  ///< 100 valid / reachable (-1 when nothing is reachable)
};
/// The chip's descent walk on per-cell codes (see the file comment), memoised along each walk.
DescentValidity descent_validity(const Grid& grid, const std::vector<double>& codes);

/// The validity every read-out must reach whose per-cell voltages lie within `delta_volt` of the
/// DC field `v_dc` (B-bit codes, LSB `lsb_volt`, the ideal quantiser or the SAR, which is the same
/// floor): 100 |safe| / |reachable|, where a cell is safe when every descent any such read-out can
/// take from it reaches a goal. Cell c is safe when (i) its best drop v_c - v_best > LSB + 2 delta
/// and v_c > LSB + delta, so that in every such read-out some neighbour has a strictly lower code
/// (also where codes clip at 0 or 2^B - 1), and (ii) every enterable neighbour n the descent may
/// choose, i.e. v_n <= v_best + LSB + 2 delta (only those can have a code <= the best's), is safe
/// or a goal. Such neighbours lie strictly below v_c, so the recursion ends (cells are visited in
/// ascending DC voltage). Two read-outs then differ in validity by at most 100 - this.
/// Dirichlet or Neumann fields (one settle) only; -1 when nothing is reachable.
double guaranteed_validity_percent(const Grid& grid, const std::vector<double>& v_dc, double lsb_volt,
                                   double delta_volt);

/// min over reachable Free cells of max over enterable neighbours of (v_cell - v_neighbour),
/// volts; +inf when no cell is reachable.
double min_descent_drop(const Grid& grid, const std::vector<double>& v_volt,
                        const std::vector<char>& reachable);
/// That max drop of every reachable Free cell (in cell order).
std::vector<double> descent_drops(const Grid& grid, const std::vector<double>& v_volt,
                                  const std::vector<char>& reachable);

}  // namespace hfgrid::sweep
