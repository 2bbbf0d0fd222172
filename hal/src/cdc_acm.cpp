#include "hal/usb/cdc_acm.hpp"

#include <algorithm>
#include <cstring>

#include "common/assert.hpp"

namespace radavoid::hal::usb {
namespace {

// USB 2.0 table 9-4 (standard request codes), 9-5 (descriptor types).
constexpr std::uint8_t kGetStatus = 0;
constexpr std::uint8_t kClearFeature = 1;
constexpr std::uint8_t kSetFeature = 3;
constexpr std::uint8_t kSetAddress = 5;
constexpr std::uint8_t kGetDescriptor = 6;
constexpr std::uint8_t kGetConfiguration = 8;
constexpr std::uint8_t kSetConfiguration = 9;
constexpr std::uint8_t kGetInterface = 10;
constexpr std::uint8_t kSetInterface = 11;
constexpr std::uint8_t kDescDevice = 1;
constexpr std::uint8_t kDescConfiguration = 2;
constexpr std::uint8_t kDescString = 3;
constexpr std::uint8_t kFeatureEndpointHalt = 0;
// CDC PSTN 1.2 table 13 (class request codes).
constexpr std::uint8_t kSetLineCoding = 0x20;
constexpr std::uint8_t kGetLineCoding = 0x21;
constexpr std::uint8_t kSetControlLineState = 0x22;
constexpr std::uint16_t kLineCodingBytes = 7;

constexpr std::uint8_t kTypeMask = 0x60U;
constexpr std::uint8_t kTypeStandard = 0x00U;
constexpr std::uint8_t kTypeClass = 0x20U;
constexpr std::uint8_t kRecipientMask = 0x1FU;
constexpr std::uint8_t kRecipientDevice = 0;
constexpr std::uint8_t kRecipientInterface = 1;
constexpr std::uint8_t kRecipientEndpoint = 2;
constexpr std::uint8_t kInterfaceComm = 0;
constexpr std::uint8_t kInterfaceData = 1;

/// Appends little-endian fields to a fixed array.
template <std::size_t N>
class Writer {
 public:
  explicit Writer(std::array<std::uint8_t, N>& out) : out_(out) {}
  Writer& u8(std::uint32_t v) {
    RADAVOID_ASSERT(pos_ < N);
    out_[pos_++] = static_cast<std::uint8_t>(v & 0xFFU);
    return *this;
  }
  Writer& u16(std::uint32_t v) { return u8(v).u8(v >> 8U); }
  [[nodiscard]] std::size_t size() const { return pos_; }

 private:
  std::array<std::uint8_t, N>& out_;
  std::size_t pos_ = 0;
};

bool valid_string(std::string_view s) noexcept {
  if (s.empty() || s.size() > kUsbMaxStringChars) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c <= 0x7E; });
}

/// Ring buffer copies in at most two pieces (the caller checked the room).
template <std::size_t N>
void ring_put(std::array<std::uint8_t, N>& ring, std::size_t head, std::size_t& count,
              std::span<const std::uint8_t> in) noexcept {
  if (in.empty()) return;
  const std::size_t tail = (head + count) % N;
  const std::size_t first = std::min(in.size(), N - tail);
  std::memcpy(ring.data() + tail, in.data(), first);
  std::memcpy(ring.data(), in.data() + first, in.size() - first);
  count += in.size();
}

template <std::size_t N>
std::size_t ring_take(const std::array<std::uint8_t, N>& ring, std::size_t& head, std::size_t& count,
                      std::span<std::uint8_t> out) noexcept {
  const std::size_t n = std::min(out.size(), count);
  if (n == 0U) return 0;
  const std::size_t first = std::min(n, N - head);
  std::memcpy(out.data(), ring.data() + head, first);
  std::memcpy(out.data() + first, ring.data(), n - first);
  head = (head + n) % N;
  count -= n;
  return n;
}

ControlReply stall() noexcept {
  return ControlReply{};
}
ControlReply no_data() noexcept {
  ControlReply r;
  r.kind = ControlKind::kNoData;
  return r;
}
ControlReply in_data(std::span<const std::uint8_t> data, std::uint16_t w_length) noexcept {
  ControlReply r;
  r.kind = ControlKind::kIn;
  r.in = data.first(std::min<std::size_t>(data.size(), w_length));
  return r;
}

}  // namespace

CdcStatus CdcAcm::init(const CdcAcmConfig& c, ControllerHooks* hooks) noexcept {
  ready_ = false;
  if (!valid_string(c.manufacturer) || !valid_string(c.product) || !valid_string(c.serial)) {
    return CdcStatus::kBadString;
  }
  if (c.max_power_ma == 0U || c.max_power_ma > 500U) return CdcStatus::kBadPower;
  if (c.vendor_id == 0U) return CdcStatus::kBadVendorId;
  config_ = c;
  hooks_ = hooks;

  // USB 2.0 table 9-8: device descriptor. Class 0xEF/0x02/0x01: the
  // interface association ECN's "multi-interface function" code.
  Writer d(device_);
  d.u8(kDeviceDescriptorBytes).u8(kDescDevice).u16(0x0200U).u8(0xEFU).u8(0x02U).u8(0x01U).u8(kEp0PacketBytes);
  d.u16(c.vendor_id).u16(c.product_id).u16(c.device_release_bcd).u8(1).u8(2).u8(3).u8(1);
  RADAVOID_ASSERT(d.size() == kDeviceDescriptorBytes);

  Writer w(config_desc_);
  // Configuration (table 9-10): bus powered, no remote wake-up; bMaxPower in 2 mA.
  w.u8(9).u8(kDescConfiguration).u16(kConfigurationDescriptorBytes).u8(2).u8(1).u8(0).u8(0x80U);
  w.u8((c.max_power_ma + 1U) / 2U);
  // Interface association (IAD ECN table 9-Z): interfaces 0..1, CDC / ACM.
  w.u8(8).u8(0x0BU).u8(kInterfaceComm).u8(2).u8(0x02U).u8(0x02U).u8(0x00U).u8(0);
  // Communication interface (table 9-12): 1 endpoint, CDC 0x02, ACM 0x02, no protocol.
  w.u8(9).u8(4).u8(kInterfaceComm).u8(0).u8(1).u8(0x02U).u8(0x02U).u8(0x00U).u8(0);
  // CDC 1.2 table 15: header functional descriptor, bcdCDC 1.20.
  w.u8(5).u8(0x24U).u8(0x00U).u16(0x0120U);
  // PSTN 1.2 table 3: call management: no call management, data interface 1.
  w.u8(5).u8(0x24U).u8(0x01U).u8(0x00U).u8(kInterfaceData);
  // PSTN 1.2 table 4: ACM: line coding + control line state (D1).
  w.u8(4).u8(0x24U).u8(0x02U).u8(0x02U);
  // CDC 1.2 table 16: union: control 0, subordinate 1.
  w.u8(5).u8(0x24U).u8(0x06U).u8(kInterfaceComm).u8(kInterfaceData);
  // Endpoint (table 9-13): notification, interrupt, 16 bytes, every 16 ms.
  w.u8(7).u8(5).u8(kEpNotify).u8(0x03U).u16(kNotifyPacketBytes).u8(16);
  // Data interface: 2 endpoints, class 0x0A.
  w.u8(9).u8(4).u8(kInterfaceData).u8(0).u8(2).u8(0x0AU).u8(0x00U).u8(0x00U).u8(0);
  w.u8(7).u8(5).u8(kEpDataOut).u8(0x02U).u16(kBulkPacketBytes).u8(0);
  w.u8(7).u8(5).u8(kEpDataIn).u8(0x02U).u16(kBulkPacketBytes).u8(0);
  RADAVOID_ASSERT(w.size() == kConfigurationDescriptorBytes);

  configuration_ = 0;
  dtr_ = rts_ = suspended_ = false;
  in_halted_ = out_halted_ = notify_halted_ = false;
  line_coding_ = LineCoding{};
  pending_request_ = 0;
  tx_head_ = tx_count_ = rx_head_ = rx_count_ = 0;
  stats_ = SerialStats{};
  cdc_stats_ = CdcStats{};
  ready_ = true;
  return CdcStatus::kOk;
}

std::size_t CdcAcm::string_descriptor(std::uint8_t index, std::span<std::uint8_t, 64> out) const noexcept {
  if (index == 0U) {  // USB 2.0 table 9-15: LANGID 0x0409 (English, United States)
    out[0] = 4;
    out[1] = kDescString;
    out[2] = 0x09;
    out[3] = 0x04;
    return 4;
  }
  std::string_view s;
  switch (index) {
    case 1:
      s = config_.manufacturer;
      break;
    case 2:
      s = config_.product;
      break;
    case 3:
      s = config_.serial;
      break;
    default:
      return 0;
  }
  // Table 9-16: UNICODE (UTF-16LE) string; ASCII maps to one code unit each.
  const std::size_t n = 2U + 2U * s.size();
  out[0] = static_cast<std::uint8_t>(n);
  out[1] = kDescString;
  for (std::size_t i = 0; i < s.size(); ++i) {
    out[2U + 2U * i] = static_cast<std::uint8_t>(s[i]);
    out[3U + 2U * i] = 0;
  }
  return n;
}

bool CdcAcm::host_connected() const noexcept {
  return ready_ && configuration_ != 0U && !suspended_ && (dtr_ || !config_.require_dtr);
}

SerialStatus CdcAcm::write(std::span<const std::uint8_t> bytes) noexcept {
  const std::uint32_t s = lock();
  if (!host_connected() || bytes.size() > tx_.size() - tx_count_) {
    ++stats_.writes_refused;
    unlock(s);
    return SerialStatus::kWouldBlock;
  }
  ring_put(tx_, tx_head_, tx_count_, bytes);
  stats_.bytes_written += static_cast<std::uint32_t>(bytes.size());
  if (hooks_ != nullptr && !bytes.empty()) hooks_->in_ready();
  unlock(s);
  return SerialStatus::kOk;
}

std::size_t CdcAcm::tx_free() const noexcept {
  const std::uint32_t s = lock();
  const std::size_t free = host_connected() ? tx_.size() - tx_count_ : 0U;
  unlock(s);
  return free;
}

std::size_t CdcAcm::read(std::span<std::uint8_t> out) noexcept {
  const std::uint32_t s = lock();
  const std::size_t n = ring_take(rx_, rx_head_, rx_count_, out);
  stats_.bytes_read += static_cast<std::uint32_t>(n);
  if (hooks_ != nullptr && n > 0U) hooks_->out_room_available();
  unlock(s);
  return n;
}

std::size_t CdcAcm::take_in(std::span<std::uint8_t> out) noexcept {
  return ring_take(tx_, tx_head_, tx_count_, out);
}

void CdcAcm::put_out(std::span<const std::uint8_t> packet) noexcept {
  const std::size_t room = rx_.size() - rx_count_;
  const std::size_t n = std::min(room, packet.size());
  ring_put(rx_, rx_head_, rx_count_, packet.first(n));
  stats_.rx_overflows += static_cast<std::uint32_t>(packet.size() - n);
}

void CdcAcm::drop_tx() noexcept {
  cdc_stats_.bytes_dropped += static_cast<std::uint32_t>(tx_count_);
  tx_head_ = 0;
  tx_count_ = 0;
}

void CdcAcm::bus_reset() noexcept {
  ++cdc_stats_.bus_resets;
  configuration_ = 0;
  dtr_ = rts_ = false;
  suspended_ = false;
  in_halted_ = out_halted_ = notify_halted_ = false;
  pending_request_ = 0;
  drop_tx();
}

void CdcAcm::suspended() noexcept {
  ++cdc_stats_.suspends;
  suspended_ = true;
}

void CdcAcm::resumed() noexcept {
  suspended_ = false;
}

void CdcAcm::disconnected() noexcept {
  ++cdc_stats_.disconnects;
  configuration_ = 0;
  dtr_ = rts_ = false;
  suspended_ = false;
  pending_request_ = 0;
  drop_tx();
}

ControlReply CdcAcm::control_setup(const SetupPacket& s, std::span<std::uint8_t, 64> scratch) noexcept {
  ++cdc_stats_.setups;
  pending_request_ = 0;
  ControlReply r = stall();
  if (ready_) {
    const std::uint8_t type = s.request_type & kTypeMask;
    if (type == kTypeStandard) {
      r = standard_request(s, scratch);
    } else if (type == kTypeClass) {
      r = class_request(s, scratch);
    }
  }
  if (r.kind == ControlKind::kStall) ++cdc_stats_.stalled_requests;
  return r;
}

ControlReply CdcAcm::standard_request(const SetupPacket& s, std::span<std::uint8_t, 64> scratch) noexcept {
  const std::uint8_t recipient = s.request_type & kRecipientMask;
  const bool in = s.device_to_host();
  switch (s.request) {
    case kGetDescriptor: {
      if (!in || recipient != kRecipientDevice) return stall();
      const auto type = static_cast<std::uint8_t>(s.value >> 8U);
      const auto index = static_cast<std::uint8_t>(s.value & 0xFFU);
      if (type == kDescDevice && index == 0U) return in_data(device_, s.length);
      if (type == kDescConfiguration && index == 0U) return in_data(config_desc_, s.length);
      if (type == kDescString) {
        const std::size_t n = string_descriptor(index, scratch);
        if (n == 0U) return stall();
        return in_data(std::span<const std::uint8_t>(scratch.data(), n), s.length);
      }
      // Device qualifier (6) and other-speed (7): a full-speed-only device stalls (9.6.2).
      return stall();
    }
    case kSetAddress: {
      if (in || recipient != kRecipientDevice || s.value > 127U || s.index != 0U || s.length != 0U) return stall();
      if (configuration_ != 0U) return stall();  // 9.4.6: not in the configured state
      ControlReply r = no_data();
      r.set_address = static_cast<std::int16_t>(s.value);
      return r;
    }
    case kGetConfiguration:
      if (!in || recipient != kRecipientDevice || s.length != 1U) return stall();
      scratch[0] = configuration_;
      return in_data(std::span<const std::uint8_t>(scratch.data(), 1), s.length);
    case kSetConfiguration: {
      if (in || recipient != kRecipientDevice || s.value > 1U || s.length != 0U) return stall();
      ControlReply r = no_data();
      r.configuration_changed = true;
      r.configuration = static_cast<std::uint8_t>(s.value);
      if (configuration_ != r.configuration) {
        dtr_ = rts_ = false;
        drop_tx();
      }
      configuration_ = r.configuration;
      in_halted_ = out_halted_ = notify_halted_ = false;
      return r;
    }
    case kGetStatus: {
      if (!in || s.length != 2U || s.value != 0U) return stall();
      scratch[0] = 0;  // bus powered, no remote wake-up; interfaces: reserved 0
      scratch[1] = 0;
      if (recipient == kRecipientInterface) {
        if (configuration_ == 0U || s.index > kInterfaceData) return stall();
      } else if (recipient == kRecipientEndpoint) {
        const auto ep = static_cast<std::uint8_t>(s.index & 0xFFU);
        if ((ep & 0x7FU) == 0U) {
          scratch[0] = 0;
        } else if (configuration_ == 0U) {
          return stall();
        } else if (ep == kEpDataIn) {
          scratch[0] = static_cast<std::uint8_t>(in_halted_ ? 1U : 0U);
        } else if (ep == kEpDataOut) {
          scratch[0] = static_cast<std::uint8_t>(out_halted_ ? 1U : 0U);
        } else if (ep == kEpNotify) {
          scratch[0] = static_cast<std::uint8_t>(notify_halted_ ? 1U : 0U);
        } else {
          return stall();
        }
      } else if (recipient != kRecipientDevice) {
        return stall();
      }
      return in_data(std::span<const std::uint8_t>(scratch.data(), 2), s.length);
    }
    case kClearFeature:
    case kSetFeature: {
      // Only ENDPOINT_HALT on the function's endpoints (no remote wake-up, no test mode at full speed).
      if (in || recipient != kRecipientEndpoint || s.value != kFeatureEndpointHalt || s.length != 0U ||
          configuration_ == 0U) {
        return stall();
      }
      const auto ep = static_cast<std::uint8_t>(s.index & 0xFFU);
      bool* flag = ep == kEpDataIn    ? &in_halted_
                   : ep == kEpDataOut ? &out_halted_
                   : ep == kEpNotify  ? &notify_halted_
                                      : nullptr;
      if (flag == nullptr) return stall();
      *flag = s.request == kSetFeature;
      ControlReply r = no_data();
      r.halt_changed = true;
      r.halt = *flag;
      r.halt_endpoint = ep;
      return r;
    }
    case kGetInterface:
      if (!in || recipient != kRecipientInterface || configuration_ == 0U || s.index > kInterfaceData ||
          s.length != 1U) {
        return stall();
      }
      scratch[0] = 0;  // one alternate setting per interface
      return in_data(std::span<const std::uint8_t>(scratch.data(), 1), s.length);
    case kSetInterface:
      if (in || recipient != kRecipientInterface || configuration_ == 0U || s.index > kInterfaceData || s.value != 0U ||
          s.length != 0U) {
        return stall();
      }
      return no_data();
    default:
      return stall();
  }
}

ControlReply CdcAcm::class_request(const SetupPacket& s, std::span<std::uint8_t, 64> scratch) noexcept {
  // PSTN 1.2 section 6.3: requests to the communication interface.
  if ((s.request_type & kRecipientMask) != kRecipientInterface || s.index != kInterfaceComm || configuration_ == 0U) {
    return stall();
  }
  const bool in = s.device_to_host();
  switch (s.request) {
    case kSetLineCoding: {
      if (in || s.length != kLineCodingBytes || s.value != 0U) return stall();
      pending_request_ = kSetLineCoding;
      ControlReply r;
      r.kind = ControlKind::kOut;
      r.out_length = kLineCodingBytes;
      return r;
    }
    case kGetLineCoding: {
      if (!in || s.length != kLineCodingBytes || s.value != 0U) return stall();
      const std::uint32_t rate = line_coding_.rate_bps;
      scratch[0] = static_cast<std::uint8_t>(rate);
      scratch[1] = static_cast<std::uint8_t>(rate >> 8U);
      scratch[2] = static_cast<std::uint8_t>(rate >> 16U);
      scratch[3] = static_cast<std::uint8_t>(rate >> 24U);
      scratch[4] = line_coding_.stop_bits;
      scratch[5] = line_coding_.parity;
      scratch[6] = line_coding_.data_bits;
      return in_data(std::span<const std::uint8_t>(scratch.data(), kLineCodingBytes), s.length);
    }
    case kSetControlLineState: {
      if (in || s.length != 0U || (s.value & ~0x3U) != 0U) return stall();
      const bool dtr = (s.value & 0x1U) != 0U;
      if (dtr_ && !dtr) drop_tx();  // the host closed the port
      dtr_ = dtr;
      rts_ = (s.value & 0x2U) != 0U;
      return no_data();
    }
    default:
      return stall();
  }
}

bool CdcAcm::control_out_done(std::span<const std::uint8_t> data) noexcept {
  const std::uint8_t request = pending_request_;
  pending_request_ = 0;
  if (request != kSetLineCoding || data.size() != kLineCodingBytes) {
    ++cdc_stats_.stalled_requests;
    return false;
  }
  LineCoding lc;
  lc.rate_bps = static_cast<std::uint32_t>(data[0]) | (static_cast<std::uint32_t>(data[1]) << 8U) |
                (static_cast<std::uint32_t>(data[2]) << 16U) | (static_cast<std::uint32_t>(data[3]) << 24U);
  lc.stop_bits = data[4];
  lc.parity = data[5];
  lc.data_bits = data[6];
  const bool bits_ok =
      lc.data_bits == 5U || lc.data_bits == 6U || lc.data_bits == 7U || lc.data_bits == 8U || lc.data_bits == 16U;
  if (lc.rate_bps == 0U || lc.stop_bits > 2U || lc.parity > 4U || !bits_ok) {
    ++cdc_stats_.stalled_requests;
    return false;
  }
  // The rate has no effect on a USB link; it is kept so GET_LINE_CODING returns it.
  line_coding_ = lc;
  return true;
}

}  // namespace radavoid::hal::usb
