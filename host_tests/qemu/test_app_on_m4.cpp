// The whole firmware application (detect, track, avoid, shape, MSP link, log
// stream) on the emulated Cortex-M4F, on the heap-free core of the emulated
// HAL (hal/emulated, as the host build runs it): it reads the stimulus app_stimulus.bin (frames and the
// flight controller's bytes of a closed-loop run, made on the host) from
// QEMU's working directory over semihosting and writes app_results_m4.bin,
// which the host compares with its own build's results
// (host_tests/qemu/app_equivalence.cmake). The image itself checks only that
// the run completed and produced frames; the comparison is the test.
#include <array>
#include <cstdint>

#include "app_vectors.hpp"
#include "cortex_m4/startup.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/ring_serial_port.hpp"
#include "hal/qemu_mps2/console.hpp"
#include "hal/qemu_mps2/semihosting.hpp"
#include "qtest.hpp"

namespace {

using namespace radavoid;
namespace av = radavoid::test::app_vectors;
using hal::qemu_mps2::console;

// The same port sizes as the host's run (radavoid_app_vectors run).
using FcPort = hal::emulated::RingSerialPort<512, 512>;
using LogPort = hal::emulated::RingSerialPort<4096, 16>;

std::array<std::uint16_t, kMaxFrameCodes> g_frame_a;
std::array<std::uint16_t, kMaxFrameCodes> g_frame_b;
hal::emulated::FedRadarFrontEnd g_radar(g_frame_a, g_frame_b);
FcPort g_fc_port;
LogPort g_log_port;
hal::emulated::EmulatedClock g_clock;
fw::Application g_app(fw::AppPorts{g_radar, g_fc_port, &g_log_port, g_clock, nullptr});
av::Workspace g_workspace;

struct Env {
  void set_time_us(std::uint64_t t) noexcept { g_clock.set_us(t); }
  bool deliver(std::span<const std::uint16_t> codes, std::uint64_t t) noexcept {
    return g_radar.deliver(codes, t) == hal::RadarStatus::kOk;
  }
  void inject_fc(std::span<const std::uint8_t> bytes) noexcept { (void)g_fc_port.inject_rx(bytes); }
  std::size_t take_fc(std::span<std::uint8_t> out) noexcept { return g_fc_port.take_tx(out); }
  std::size_t take_log(std::span<std::uint8_t> out) noexcept { return g_log_port.take_tx(out); }
};

class SemihostSource final : public av::ByteSource {
 public:
  explicit SemihostSource(int handle) noexcept : handle_(handle) {}
  bool read_exact(std::span<std::uint8_t> out) noexcept override {
    return out.empty() || hal::qemu_mps2::semihost_read(handle_, out) == out.size();
  }

 private:
  int handle_;
};

class SemihostSink final : public av::ByteSink {
 public:
  explicit SemihostSink(int handle) noexcept : handle_(handle) {}
  bool write(std::span<const std::uint8_t> bytes) noexcept override {
    return hal::qemu_mps2::semihost_write(handle_, bytes);
  }

 private:
  int handle_;
};

}  // namespace

extern "C" int app_main() {
  const int in = hal::qemu_mps2::semihost_open("app_stimulus.bin", hal::qemu_mps2::SemihostOpenMode::kReadBinary);
  const int out = hal::qemu_mps2::semihost_open("app_results_m4.bin", hal::qemu_mps2::SemihostOpenMode::kWriteBinary);
  QCHECK(in >= 0);
  QCHECK(out >= 0);
  if (in >= 0 && out >= 0) {
    SemihostSource source(in);
    SemihostSink sink(out);
    Env env;
    av::RunCounts counts;
    const av::RunStatus status = av::run_stimulus(source, sink, env, g_app, g_workspace, counts);
    console() << "app on m4: status " << static_cast<std::uint32_t>(status) << ", " << counts.frames_processed
              << " frames processed of " << counts.frames_delivered << ", " << counts.fc_tx_bytes
              << " bytes to the FC, " << counts.log_bytes << " log bytes, " << static_cast<std::uint32_t>(counts.turns)
              << " main-loop turns\n";
    console() << "app on m4: stack high-water " << board::stack_high_water_bytes() << " of "
              << board::stack_size_bytes() << " bytes\n";
    QCHECK(status == av::RunStatus::kOk);
    QCHECK(counts.frames_processed > 0U);
    QCHECK(counts.frames_processed == counts.frames_delivered);
  }
  if (in >= 0) hal::qemu_mps2::semihost_close(in);
  if (out >= 0) hal::qemu_mps2::semihost_close(out);
  radavoid::qtest::finish();
}
