#pragma once
/// @file
/// A heap-free serial port with a minimal flight controller behind it, for the
/// emulated Cortex-M4F (the QEMU target tests and the benchmarks): every whole v1
/// request written is answered at once with a canned Betaflight-like reply
/// (docs/msp.md). MSP_RC echoes the last MSP_SET_RAW_RC in the FC's internal order
/// (AETR map: raw CH3 throttle and CH4 yaw swap places). Answering inside
/// write(), it needs no turn of its own: in the main-loop rig its FcSide is
/// LoopbackFcSide (rig/main_loop_rig.hpp). The full FC model with its own
/// decoder and timing lives in tools/sim/include/sim/fc_model.hpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/msp/codec.hpp"
#include "firmware/msp/messages.hpp"
#include "hal/serial_port.hpp"

namespace radavoid::rig {

class LoopbackFcPort final : public hal::SerialPort {
 public:
  hal::SerialStatus write(std::span<const std::uint8_t> bytes) noexcept override {
    if (bytes.size() > tx_free()) return hal::SerialStatus::kWouldBlock;
    last_len = bytes.size();
    for (std::size_t i = 0; i < bytes.size(); ++i) last[i] = bytes[i];
    ++frames_written;
    answer(bytes);
    return hal::SerialStatus::kOk;
  }
  [[nodiscard]] std::size_t tx_free() const noexcept override { return last.size(); }
  std::size_t read(std::span<std::uint8_t> out) noexcept override {
    std::size_t n = 0;
    while (n < out.size() && rx_pos_ < rx_len_) out[n++] = rx_[rx_pos_++];
    if (rx_pos_ == rx_len_) rx_pos_ = rx_len_ = 0;
    return n;
  }
  [[nodiscard]] hal::SerialStats stats() const noexcept override { return {}; }

  std::array<std::uint8_t, kMaxMspTxFrame> last{};  // the last frame written
  std::size_t last_len = 0;
  std::uint32_t frames_written = 0;
  std::uint32_t rc_frames_written = 0;

 private:
  void reply(std::uint16_t cmd, std::span<const std::uint8_t> payload) noexcept {
    std::array<std::uint8_t, 64> f{};
    const fw::msp::EncodeResult r = fw::msp::encode_request(fw::msp::Version::kV1, cmd, payload, f);
    if (r.status != fw::msp::EncodeStatus::kOk || rx_len_ + r.size > rx_.size()) return;
    f[2] = '>';  // neither the XOR nor the CRC covers the direction byte
    for (std::size_t i = 0; i < r.size; ++i) rx_[rx_len_++] = f[i];
  }
  void answer(std::span<const std::uint8_t> req) noexcept {
    if (req.size() < 6 || req[0] != '$' || req[1] != 'M') return;
    const std::size_t n = req[3];
    const std::span<const std::uint8_t> p = req.subspan(5, n);
    switch (req[4]) {
      case fw::msp::kMspApiVersion: {
        const std::uint8_t v[] = {0x00, 0x01, 0x31};
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspFcVariant: {
        const std::uint8_t v[] = {'B', 'T', 'F', 'L'};
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspFcVersion: {
        const std::uint8_t v[] = {4, 5, 1};
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspBoxIds: {
        const std::uint8_t v[] = {0, 1, 2, 27, 50};
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspSetRawRc:
        ++rc_frames_written;
        rc_len_ = n < rc_.size() ? n : rc_.size();
        for (std::size_t i = 0; i < rc_len_; ++i) rc_[i] = p[i];
        reply(req[4], {});
        return;
      case fw::msp::kMspRc: {
        std::array<std::uint8_t, 8> v = {0xdc, 0x05, 0xdc, 0x05, 0xdc, 0x05, 0xdc, 0x05};
        for (std::size_t i = 0; i < rc_len_ && i < 8; ++i) v[i] = rc_[i];
        if (rc_len_ >= 8) {  // raw AETR -> internal roll, pitch, yaw, throttle
          v[4] = rc_[6];
          v[5] = rc_[7];
          v[6] = rc_[4];
          v[7] = rc_[5];
        }
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspStatus: {  // mode flags: ARM (position 0) and the override box (position 4)
        const std::uint8_t v[] = {0xD0, 0x07, 0, 0, 0x23, 0, 0x11, 0, 0, 0, 0};
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspAttitude: {
        const std::uint8_t v[] = {0x83, 0xFF, 0x1E, 0x00, 0x0F, 0x01};
        reply(req[4], v);
        return;
      }
      case fw::msp::kMspAltitude: {
        const std::uint8_t v[] = {0x7B, 0, 0, 0, 0xFB, 0xFF};
        reply(req[4], v);
        return;
      }
      default:
        return;
    }
  }

  std::array<std::uint8_t, 256> rx_{};
  std::size_t rx_len_ = 0;
  std::size_t rx_pos_ = 0;
  std::array<std::uint8_t, 36> rc_{};
  std::size_t rc_len_ = 0;
};

}  // namespace radavoid::rig
