// The settle time the host driver programs: a bound, computed on the host from the programmed
// cell map and the chip's datasheet RC constant, after which every node is within a fraction of
// an LSB of its final voltage (docs/chip-driver.md, "Settle time").
//
// Model (linear RC network, uniform node capacitance C, channel on-resistance R): the node
// voltages obey C dv/dt = -G v + b with G = L / R, L the grounded graph Laplacian of the on
// channels (clamped cells held, or tied to their supply through the switch conductance). The
// error e = v - v_inf then is e(t) = exp(-L t / (R C)) e(0), and since L is symmetric positive
// definite on every component that holds a clamp or touches the ring,
//     |e(t)|_inf <= |e(t)|_2 <= exp(-lambda_min t / (R C)) |e(0)|_2 <= exp(-lambda_min t / RC) sqrt(n) V_high
// (every voltage lies in [0, V_high], maximum principle). The chip settles to `error_lsb` LSB
// (LSB = V_high / 2^B) once
//     t >= tau_1 ln(sqrt(n) 2^B / error_lsb),   tau_1 = R C / lambda_min.
// For the empty N x N array with the ring, lambda_min = 8 sin^2(pi / (2 (N + 1))) (the product of
// two 1-D Dirichlet Laplacians' smallest eigenvalues 4 sin^2(pi / (2 (N + 1))); Strang,
// "Computational Science and Engineering", 2007, §1.5). For an obstacle map the host bounds
// 1/lambda_min = rho(L^{-1}) from above by the Collatz-Wielandt inequality: L^{-1} >= 0 (L is
// a nonsingular M-matrix; Berman & Plemmons, "Nonnegative Matrices in the Mathematical Sciences",
// 1994, ch. 6), so for any x > 0, rho(L^{-1}) <= max_i (L^{-1} x)_i / x_i (ibid., ch. 2, Cor. 1.12).
// Starting from x = 1 and iterating x <- L^{-1} x (inverse power iteration, one sparse Cholesky
// factorisation) the bound decreases to rho; every iterate is a valid upper bound, so the settle
// time is never early for the linear model — however slow the map's corridors make it.
#pragma once

#include <cstdint>
#include <vector>

#include "hfgrid/core/grid.h"

namespace hfgrid {

/// The datasheet figures the driver needs and the chip does not report in its registers.
struct ChipAnalogSpec {
  double r_on_ohm = 10e3;        ///< channel on-resistance at the programmed gate DAC code, worst case
                                 ///< over the operating range (MOSFET: largest over V_s, V_ds, mismatch)
  double c_node_farad = 50e-15;  ///< node capacitance to ground
  double r_switch_ohm = 0.0;     ///< clamp switch on-resistance; 0 = ideal clamps
  /// The rail clamp topology (docs/analog-model.md): channels at a clamped cell end at its supply
  /// rail, so the free cells settle as with ideal clamps and each clamped node on its own
  /// through its switch (time constant r_switch C).
  bool rail_clamps = false;
  double clock_hz = 100e6;  ///< PCLK frequency
  double rc_s() const { return r_on_ohm * c_node_farad; }
};

struct SettleBound {
  double lambda_min = 0.0;   ///< lower bound of the smallest eigenvalue of L (units 1/R)
  double lambda_ray = 0.0;   ///< Rayleigh-quotient estimate of it (from above; for the report)
  double tau_s = 0.0;        ///< slowest time constant bound R C / lambda_min, seconds
  double settle_s = 0.0;     ///< tau ln(sqrt(n) 2^B / error_lsb), seconds
  std::uint64_t cycles = 0;  ///< ceil(settle_s clock_hz), at least 1
  Index nodes = 0;           ///< state nodes of the settling components
  Index floating = 0;        ///< free cells in components with no clamp and no ring (never settle)
  int iterations = 0;        ///< inverse power iterations used
};

/// The settle the host programs: `fixed_cycles` when non-zero, else the bound times `margin`
/// (>= 1), rounded up.
std::uint64_t settle_cycles_for(const SettleBound& bound, std::uint64_t fixed_cycles, double margin);

/// The settle bound for `cells` (W*H kinds of the array, x fastest; the border ring fixed high).
/// Throws InputError on a size mismatch or a nonpositive spec value.
SettleBound settle_bound(const std::vector<CellKind>& cells, unsigned width, unsigned height,
                         const ChipAnalogSpec& spec, unsigned adc_bits, double error_lsb = 0.5);

/// The empty-array slowest time constant R C / (8 sin^2(pi / (2 (N + 1)))), seconds (N x N).
double empty_array_tau_s(unsigned n, const ChipAnalogSpec& spec);

}  // namespace hfgrid
