// The host link on the emulated Cortex-M4F: command frames encoded and
// decoded, a raw-frame record streamed into a port and checked against the
// block encoders (COBS, CRC-16, the stock frame message) on the target, and
// the XMC4700 flash driver's sequences on the RAM register bank (no heap).
#include <cstdint>

#include "firmware/hostlink/frame_record.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "firmware/hostlink/ifx_frame_message.hpp"
#include "firmware/log/cobs.hpp"
#include "firmware/log/crc16.hpp"
#include "hal/xmc4700/config_flash.hpp"
#include "hal/xmc4700/mmio_ram.hpp"
#include "qtest.hpp"

namespace {
using namespace radavoid;

/// A port with a fixed buffer (what the USB CDC driver's ring would be).
class BufferPort final : public hal::SerialPort {
 public:
  hal::SerialStatus write(std::span<const std::uint8_t> b) noexcept override {
    if (b.size() > sizeof(buf_) - n_) return hal::SerialStatus::kWouldBlock;
    for (const std::uint8_t x : b) buf_[n_++] = x;
    return hal::SerialStatus::kOk;
  }
  [[nodiscard]] std::size_t tx_free() const noexcept override { return sizeof(buf_) - n_; }
  std::size_t read(std::span<std::uint8_t>) noexcept override { return 0; }
  [[nodiscard]] hal::SerialStats stats() const noexcept override { return {}; }
  std::uint8_t buf_[8192]{};
  std::size_t n_ = 0;
};

std::uint16_t g_codes[16 * 64 * 4];
std::uint8_t g_message[fw::hostlink::frame_message_bytes(16 * 64 * 4)];
std::uint8_t g_payload[16 + sizeof(g_message) + 2];
std::uint8_t g_decoded[sizeof(g_payload) + 16];

void commands_on_target() {
  std::uint8_t frame[fw::hostlink::kMaxCommandFrameBytes] = {};
  const std::size_t n = fw::hostlink::encode_command(0x0102, "set cfar_pfa = 1e-6", frame);
  QCHECK(n > 0);
  fw::hostlink::CommandDecoder d;
  bool done = false;
  for (std::size_t i = 0; i < n; ++i) done = d.push(frame[i]) || done;
  QCHECK(done);
  QCHECK(d.request_id() == 0x0102);
  QCHECK(d.text() == "set cfar_pfa = 1e-6");
  frame[1] ^= 0x10U;
  for (std::size_t i = 0; i < n; ++i) (void)d.push(frame[i]);
  QCHECK(d.stats().bad_frames == 1);
}

void frame_record_on_target() {
  std::uint32_t x = 12345;
  for (auto& c : g_codes) {
    x = x * 1664525U + 1013904223U;
    c = static_cast<std::uint16_t>(x >> 20U);  // 12 bits
  }
  static BufferPort port;
  const hal::RawFrame f{g_codes, 16, 64, 42, 0x0000000100000002ULL};
  QCHECK(fw::hostlink::send_frame_record(port, f, 9) == fw::hostlink::RecordStatus::kOk);
  // The same record from the block encoders.
  std::size_t m = 0;
  QCHECK(fw::hostlink::encode_frame_message(g_codes, {16, 64}, 42, fw::hostlink::kRecordEndpoint, g_message, m) ==
         fw::hostlink::MessageStatus::kOk);
  const std::uint8_t head[16] = {1, 6, 9, 0, 42, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 0};
  std::size_t k = 0;
  for (const std::uint8_t b : head) g_payload[k++] = b;
  for (std::size_t i = 0; i < m; ++i) g_payload[k++] = g_message[i];
  const std::uint16_t crc = fw::log::crc16_ccitt_false(std::span<const std::uint8_t>(g_payload, k));
  QCHECK(port.n_ > 2 && port.buf_[port.n_ - 1] == 0x00);
  const std::ptrdiff_t d = fw::log::cobs_decode(std::span<const std::uint8_t>(port.buf_, port.n_ - 1), g_decoded);
  QCHECK(d == static_cast<std::ptrdiff_t>(k + 2));
  bool same = true;
  for (std::size_t i = 0; i < k; ++i) same = same && g_decoded[i] == g_payload[i];
  QCHECK(same);
  QCHECK(g_decoded[k] == (crc & 0xFFU) && g_decoded[k + 1] == (crc >> 8U));
  // No room: nothing written.
  const std::size_t before = port.n_;
  QCHECK(fw::hostlink::send_frame_record(port, f, 10) == fw::hostlink::RecordStatus::kNoRoom);
  QCHECK(port.n_ == before);
}

void flash_driver_on_target() {
  namespace fl = hal::xmc4700::flash;
  hal::xmc4700::mmio_ram::reset();
  // A flash that accepts every command at once (the status bits the driver
  // checks), and never becomes busy.
  hal::xmc4700::mmio_ram::poke(fl::kFsr, fl::kFsrErase | fl::kFsrPfpage | fl::kFsrProg);
  hal::xmc4700::Xmc4700ConfigFlash flash;
  QCHECK(flash.erase_bank(0) == hal::FlashStatus::kOk);
  // The RAM bank keeps only the last word written to each address: the page
  // does not read back, which the driver must notice.
  std::uint8_t page[256];
  for (std::size_t i = 0; i < sizeof page; ++i) page[i] = static_cast<std::uint8_t>(i + 1U);
  QCHECK(flash.program_page(1, 0, page) == hal::FlashStatus::kFailed);
  QCHECK(flash.diagnostics().verify_errors == 1);
  // A sequence error is reported as a failure.
  hal::xmc4700::mmio_ram::poke(fl::kFsr, fl::kFsrSqer);
  QCHECK(flash.erase_bank(1) == hal::FlashStatus::kFailed);
  QCHECK(flash.diagnostics().sequence_errors == 1);
  QCHECK(flash.erase_bank(2) == hal::FlashStatus::kOutOfRange);
}

}  // namespace

extern "C" int app_main() {
  commands_on_target();
  frame_record_on_target();
  flash_driver_on_target();
  radavoid::qtest::finish();
}
