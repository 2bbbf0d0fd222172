// The QEMU benchmark image: one line per figure. Later stages add their
// kernels and pipeline stages here.
#include "avoidance/swept_disc_check.hpp"
#include "bench.hpp"
#include "cortex_m4/startup.hpp"
#include "hal/qemu_mps2/console.hpp"
#include "hal/qemu_mps2/semihosting.hpp"
#include "tracking/mahalanobis.hpp"

namespace radavoid::bench {

void run_app_benchmarks() noexcept;
void run_avoidance_benchmarks() noexcept;
void run_board_benchmarks() noexcept;
void run_msp_benchmarks() noexcept;
void run_dsp_benchmarks() noexcept;
void run_tracking_benchmarks() noexcept;
void run_faults_benchmarks() noexcept;
void run_hostlink_benchmarks() noexcept;
void run_usb_benchmarks() noexcept;
void run_recovery_benchmarks() noexcept;

void report(const char* name, std::uint64_t value, const char* unit) noexcept {
  hal::qemu_mps2::console() << "bench " << name << " " << value << " " << unit << "\n";
}

}  // namespace radavoid::bench

extern "C" int app_main() {
  using namespace radavoid;
  hal::qemu_mps2::instruction_counter_start();
  bench::run_app_benchmarks();  // first: its stack high-water mark is the application's alone

  tracking::MeasurementMatrix s;
  s << 0.04F, 0.001F, 0.0F, 0.001F, 0.0025F, 0.0F, 0.0F, 0.0F, 0.09F;
  volatile float sink = 0.0F;
  tracking::MeasurementVector nu(0.3F, -0.02F, 0.1F);
  bench::report(
      "mahalanobis_3x3",
      bench::instructions_per_call([&] { sink = tracking::mahalanobis_squared(nu, s).distance_squared; }, 1000),
      "instr");

  const avoidance::SweptDisc path{{0.0F, 0.0F}, {1.6F, 0.1F}, 0.15F};
  const avoidance::Disc pole{{1.2F, 0.35F}, 0.45F};
  volatile int contact = 0;
  bench::report("swept_disc_contact",
                bench::instructions_per_call(
                    [&] { contact = static_cast<int>(avoidance::swept_disc_contact(path, pole)); }, 1000),
                "instr");
  bench::run_dsp_benchmarks();
  bench::run_tracking_benchmarks();
  (void)sink;
  (void)contact;
  bench::run_avoidance_benchmarks();
  bench::run_board_benchmarks();
  bench::run_msp_benchmarks();
  bench::run_faults_benchmarks();
  bench::run_hostlink_benchmarks();
  bench::run_usb_benchmarks();
  bench::run_recovery_benchmarks();
  // After every stage above ran: how deep the stack went (QEMU build, the
  // same code as the firmware's pipeline stages).
  bench::report("stack_high_water_bytes", board::stack_high_water_bytes(), "bytes");
  hal::qemu_mps2::semihost_exit(0);
}
