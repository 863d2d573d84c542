// Common SystemC vocabulary of the rtl modules: the types they use and the trace helper.
#pragma once

#include <systemc>

#include "hfgrid/rtl/cell_codes.h"
#include "hfgrid/rtl/register_map.h"

namespace hfgrid::rtl {

using sc_core::sc_in;
using sc_core::sc_module;
using sc_core::sc_module_name;
using sc_core::sc_out;
using sc_core::sc_signal;
using sc_core::sc_trace_file;
using sc_core::sc_vector;
using sc_dt::sc_bv;
using sc_dt::sc_uint;

using Word = sc_uint<32>;  ///< one APB data word
/// Entries in the burst FIFO, as STATUS.FIFO_LEVEL reports them.
using FifoLevel = sc_uint<regmap::status::kFifoLevelBits>;

/// Traces a signal or port under its hierarchical name; a null file traces nothing.
template <typename S>
void trace_sig(sc_trace_file* tf, const S& sig) {
  if (tf != nullptr) sc_core::sc_trace(tf, sig, sig.name());
}

template <typename S>
void trace_vec(sc_trace_file* tf, const sc_vector<S>& vec) {
  for (const S& s : vec) trace_sig(tf, s);
}

/// The register load x = x_next of the clocked processes. The signal is written only when its
/// value changes: the same register behaviour, without the cost of a write that holds a value.
template <typename T>
void load(sc_signal<T>& x, const sc_signal<T>& x_next) {
  if (!(x_next.read() == x.read())) x.write(x_next.read());
}

/// Compile-time geometry of a W x H array inside its fixed border ring.
template <unsigned W, unsigned H>
struct Geometry {
  static_assert(W >= 2 && H >= 2, "the array needs at least 2 x 2 cells");
  static_assert(W * H <= regmap::kMaxCells, "node indices must fit the 16-bit register fields");
  static_assert(W * H % regmap::kCellsPerWord == 0, "the array must hold a whole number of CELL_DATA words");
  static constexpr unsigned kWidth = W;
  static constexpr unsigned kHeight = H;
  static constexpr unsigned kCells = W * H;
  static constexpr unsigned kNodeBits = bits_for(kCells - 1);
  static constexpr unsigned kCoordBits = bits_for((W > H ? W : H) - 1);
  /// Channels along x, ring included: edge x + (W + 1) * y joins cells (x - 1, y) and (x, y).
  static constexpr unsigned kHEdges = (W + 1) * H;
  /// Channels along y, ring included: edge x + W * y joins cells (x, y - 1) and (x, y).
  static constexpr unsigned kVEdges = W * (H + 1);
};

}  // namespace hfgrid::rtl
