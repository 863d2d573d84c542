// The emulated chip: rtl::Chip<W,H,B> + AnalogCore<W,H,B> + ApbTransport in one SystemC design,
// elaborated once per process, driven from outside the simulation through sc_start / sc_pause.
// With HostBus::Tlm the design also holds the TLM-2.0 target (tlm_apb_bridge.h) and the host's
// initiator bound to it (tlm_host_initiator.h).
#include "hfgrid/cosim/emulated_chip.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <systemc>

#include "chip_sim.h"
#include "hfgrid/core/error.h"
#include "hfgrid/rtl/built_chips.h"
#include "tlm_host_initiator.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
namespace {
constexpr std::size_t kUnusedStackBytes = 256 * 1024;  // below the current frame, of the 8 MiB main stack
constexpr std::size_t kUnwoundStackBytes = 32 * 1024;  // above it: the frames up to the caller's catch
}  // namespace
#endif

namespace hfgrid::cosim {

namespace {

using detail::ChipSim;

std::atomic<bool> g_elaborated{false};  // SystemC elaborates one design per process

// SystemC appends ".vcd" to the trace file's name.
std::string vcd_base_name(const std::string& path) {
  return path.size() > 4 && path.substr(path.size() - 4) == ".vcd" ? path.substr(0, path.size() - 4) : path;
}

void validate(const CosimConfig& cfg) {
  if (!rtl::is_built_array(cfg.array))
    throw InputError("array (--array): " + std::to_string(cfg.array) + " is not built (expected " +
                     rtl::built_arrays_text() + ")");
  if (!rtl::is_built_adc_bits(cfg.adc_bits))
    throw InputError("adc_bits (--adc-bits): " + std::to_string(cfg.adc_bits) + " is not built (expected " +
                     rtl::built_adc_bits_text() + ")");
  if (!std::isfinite(cfg.clock_hz) || cfg.clock_hz < 1e3 || cfg.clock_hz > 1e11)
    throw InputError("clock_hz (--clock-hz): must be in [1e3, 1e11] Hz (the period is counted in ps)");
  const Index cells = static_cast<Index>(cfg.array) * cfg.array;
  for (Index n : cfg.traced_nodes)
    if (n < 0 || n >= cells)
      throw InputError("traced node " + std::to_string(n) + " (--trace-node): outside the " +
                       std::to_string(cfg.array) + "x" + std::to_string(cfg.array) + " array");
  if (cfg.max_wait_states == 0) throw InputError("max_wait_states: must be >= 1");
  emulator::validate(cfg.analog);
}

}  // namespace

HostBus parse_host_bus(const std::string& text, const std::string& what) {
  if (text == "apb") return HostBus::Apb;
  if (text == "tlm") return HostBus::Tlm;
  throw InputError(what + ": unknown host bus '" + text + "' (expected apb|tlm)");
}

const char* to_string(HostBus bus) { return bus == HostBus::Apb ? "apb" : "tlm"; }

namespace detail {

Elaboration::Elaboration(const CosimConfig& config, SimOptions options) {
  validate(config);
  // The analog engine first (no SystemC): every parameter error is an InputError before the
  // process's one elaboration is used up.
  engine = std::make_unique<AnalogEngine>(config.array, config.array, config.adc_bits, config.analog,
                                          config.noise_seed, config.comparator_offset_volt,
                                          config.record_samples, config.adc_lanes);
  if (g_elaborated.exchange(true)) {
#if defined(__SANITIZE_ADDRESS__)
    // SystemC's coroutines (QuickThreads) switch stacks without telling AddressSanitizer (Debian's
    // libsystemc has no __sanitizer_start_switch_fiber annotations), so after a simulation ASan no
    // longer knows the main stack's bounds: its handler of the throw below leaves the redzones of
    // the frames this exception unwinds (and of deeper ones that ran before) in place, and then
    // reports its own write into them as an overflow (its warning says "False positive error
    // reports may follow" and cites github.com/google/sanitizers/issues/189, stack switching).
    // Clear the shadow of the stack below this frame (unused) and of the few frames above it that
    // the throw unwinds to its catch, before throwing.
    char here = 0;
    __asan_unpoison_memory_region(&here - kUnusedStackBytes, kUnusedStackBytes + kUnwoundStackBytes);
#endif
    throw Error(
        "EmulatedChip, TlmChip: one emulated chip per process (SystemC elaborates one design per "
        "process and cannot start another after a simulation ran); run a second chip in another "
        "process");
  }
  if (options.quiet) {
    setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 0);  // keep stdout clean (the CLI's JSON)
    sc_core::sc_report_handler::set_actions(sc_core::SC_INFO,
                                            sc_core::SC_DO_NOTHING);  // e.g. VCD timescale notes
  }
  const double period_ps = std::round(1e12 / config.clock_hz);
  period = sc_core::sc_time(period_ps, sc_core::SC_PS);
  switch (config.array) {  // validate() admitted only the built sizes (rtl/built_chips.h)
    case 16: sim = make_sim<16>(config, period, *engine, options); break;
    case 64: sim = make_sim<64>(config, period, *engine, options); break;
    case 100: sim = make_sim<100>(config, period, *engine, options); break;
    case 128: sim = make_sim<128>(config, period, *engine, options); break;
    case 256: sim = make_sim<256>(config, period, *engine, options); break;
    default:
      throw Error("EmulatedChip: array " + std::to_string(config.array) +
                  " passed validation but is not built");
  }
  if (!config.vcd_path.empty()) {
    tf = sc_core::sc_create_vcd_trace_file(vcd_base_name(config.vcd_path).c_str());
    if (tf == nullptr) throw InputError("vcd_path (--vcd): cannot create " + config.vcd_path);
    tf->set_time_unit(1, sc_core::SC_PS);  // the time resolution (and no SystemC info message)
    sim->trace(tf);
  }
}

Elaboration::~Elaboration() {
  if (tf != nullptr) sc_core::sc_close_vcd_trace_file(tf);
}

}  // namespace detail

struct EmulatedChip::Impl {
  CosimConfig cfg;
  detail::Elaboration elab;
  sc_core::sc_time period;
  /// The host's TLM-2.0 initiator (HostBus::Tlm), bound to the chip's target socket.
  std::unique_ptr<detail::TlmHostInitiator> initiator;
  sc_core::sc_time last_transfer;
  bool failed = false;
  std::string failure;

  explicit Impl(const CosimConfig& config)
      : cfg(config),
        elab(config,
             detail::SimOptions{
                 .tlm_target = config.host_bus == HostBus::Tlm, .reset_at_start = false, .quiet = true}),
        period(elab.period) {
    if (config.host_bus == HostBus::Tlm) {
      initiator = std::make_unique<detail::TlmHostInitiator>("host_initiator");
      initiator->socket.bind(*elab.sim->target_socket());
    }
  }

  ChipSim& sim() { return *elab.sim; }

  void check_usable() const {
    if (failed)
      throw Error("EmulatedChip: an earlier error left the simulation in an undefined state: " + failure);
  }

  // Runs the posted command to its host point, at most `bound_cycles` cycles; rethrows a
  // process's error; a command that does not finish in its bound is an Error (never a hang).
  // `by_initiator`: the command was posted to the host's TLM initiator, not to the transport.
  void run(std::uint64_t bound_cycles, const char* what, bool by_initiator = false) {
    const double bound = static_cast<double>(bound_cycles) + 4.0;
    sc_core::sc_start(period * bound);
    if (std::exception_ptr e = elab.take_error()) {
      failed = true;
      try {
        std::rethrow_exception(e);
      } catch (const std::exception& ex) {
        failure = ex.what();
      }
      std::rethrow_exception(e);
    }
    if (!(by_initiator ? initiator->done() : sim().transport().done())) {
      failed = true;
      failure = std::string(what) + " did not finish within " + std::to_string(bound_cycles) + " cycles";
      throw Error("EmulatedChip: " + failure);
    }
  }

  // One register access through the host bus.
  rtl::BusRead transfer(bool write, std::uint32_t addr, std::uint32_t data) {
    check_usable();
    const std::uint64_t bound = static_cast<std::uint64_t>(cfg.max_wait_states) + 4;
    rtl::BusRead r;
    if (initiator) {
      initiator->post(write, addr, data);
      run(bound, write ? "a TLM write" : "a TLM read", true);
      last_transfer = initiator->seen();
      r.status =
          initiator->response() == tlm::TLM_OK_RESPONSE ? rtl::BusStatus::Ok : rtl::BusStatus::SlaveError;
      r.data = initiator->rdata();
    } else {
      ApbTransport& t = sim().transport();
      const sc_core::sc_time start = sc_core::sc_time_stamp();
      t.post_transfer(write, addr, data);
      run(bound, write ? "an APB write" : "an APB read");
      last_transfer = sc_core::sc_time_stamp() - start;
      r.status = t.slave_error() ? rtl::BusStatus::SlaveError : rtl::BusStatus::Ok;
      r.data = t.rdata();
    }
    return r;
  }
};

EmulatedChip::EmulatedChip(const CosimConfig& config) : impl_(std::make_unique<Impl>(config)) {
  impl_->sim().transport().post_reset();
  impl_->run(16, "the reset");
}

EmulatedChip::~EmulatedChip() = default;

rtl::BusRead EmulatedChip::read(std::uint32_t addr) { return impl_->transfer(false, addr, 0); }

rtl::BusStatus EmulatedChip::write(std::uint32_t addr, std::uint32_t data) {
  return impl_->transfer(true, addr, data).status;
}

bool EmulatedChip::irq() const { return impl_->elab.sim->irq(); }

void EmulatedChip::run_cycles(std::uint64_t n) {
  Impl& m = *impl_;
  m.check_usable();
  m.sim().transport().post_idle(n);
  m.run(n, "run_cycles");
}

bool EmulatedChip::wait_irq(std::uint64_t max_cycles) {
  Impl& m = *impl_;
  m.check_usable();
  m.sim().transport().post_wait_irq(max_cycles);
  m.run(max_cycles, "wait_irq");
  return m.sim().transport().irq_seen();
}

std::uint64_t EmulatedChip::cycles() const {
  const sc_core::sc_time first = impl_->sim().transport().first_edge();
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (now < first) return 0;
  return static_cast<std::uint64_t>((now - first).value() / impl_->period.value()) + 1;
}

double EmulatedChip::sim_time_s() const { return sc_core::sc_time_stamp().to_seconds(); }
double EmulatedChip::clock_period_s() const { return impl_->period.to_seconds(); }
unsigned EmulatedChip::last_wait_states() const { return impl_->sim().transport().wait_states(); }
double EmulatedChip::last_transfer_s() const { return impl_->last_transfer.to_seconds(); }
std::uint64_t EmulatedChip::transfers() const { return impl_->sim().transport().transfers(); }

std::vector<double> EmulatedChip::node_voltages() const {
  impl_->check_usable();
  impl_->sim().sync_analog();
  return impl_->elab.engine->emulator().voltages();
}

double EmulatedChip::max_error_to_dc_volt() const {
  impl_->check_usable();
  impl_->sim().sync_analog();
  return impl_->elab.engine->emulator().max_error_to_dc();
}

const emulator::Emulator& EmulatedChip::analog() const {
  impl_->sim().sync_analog();
  return impl_->elab.engine->emulator();
}

const AnalogEngine& EmulatedChip::engine() const { return *impl_->elab.engine; }
const CosimConfig& EmulatedChip::config() const { return impl_->cfg; }

double EmulatedChip::standalone_settling_time_s(double tol_volt, double t_max_s) const {
  const AnalogEngine& a = *impl_->elab.engine;
  const double t_change = a.config_log().changes.back().t_s;
  emulator::Emulator e = AnalogEngine::replay(a.config_log(), a.params(), t_change);
  const emulator::SettleResult r = e.run_until_settled(tol_volt, t_max_s);
  return r.settled ? r.settling_time_s : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace hfgrid::cosim

// libsystemc.so defines main() and references sc_main. Programs that use EmulatedChip have their
// own main() (SystemC is started from inside EmulatedChip), so this weak definition only
// satisfies the link; a program with its own sc_main overrides it.
extern "C" __attribute__((weak)) int sc_main(int, char**) {
  std::fputs("hfgrid::cosim: this program has no sc_main (it drives SystemC through EmulatedChip)\n", stderr);
  return 2;
}
