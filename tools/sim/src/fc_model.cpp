#include "sim/fc_model.hpp"

#include <cmath>
#include <cstddef>

namespace radavoid::sim {
namespace {

constexpr std::uint16_t kApiVersion = 1;
constexpr std::uint16_t kFcVariant = 2;
constexpr std::uint16_t kFcVersion = 3;
constexpr std::uint16_t kStatus = 101;
constexpr std::uint16_t kRc = 105;
constexpr std::uint16_t kAttitude = 108;
constexpr std::uint16_t kAltitude = 109;
constexpr std::uint16_t kBoxIds = 119;
constexpr std::uint16_t kSetRawRc = 200;
constexpr std::uint16_t kSensorRangefinder = 0x1F01;
constexpr std::uint64_t kBitUs = 10ULL * 1000000ULL;  // 10 bits per byte, in bit-microseconds per baud

void put16(std::vector<std::uint8_t>& p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  p.push_back(static_cast<std::uint8_t>(u));
  p.push_back(static_cast<std::uint8_t>(u >> 8U));
}
void put32(std::vector<std::uint8_t>& p, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (unsigned i = 0; i < 4; ++i) p.push_back(static_cast<std::uint8_t>(u >> (8U * i)));
}
std::int32_t rounded(double v) {
  return static_cast<std::int32_t>(std::lround(v));
}

}  // namespace

FcMspDecoder::FcMspDecoder() {
  for (int i = 0; i < 256; ++i) {
    auto c = static_cast<std::uint8_t>(i);
    for (int k = 0; k < 8; ++k) c = static_cast<std::uint8_t>((c & 0x80) ? ((c << 1) ^ 0xD5) : (c << 1));
    table_[static_cast<std::size_t>(i)] = c;
  }
}

std::uint8_t FcMspDecoder::crc(const std::vector<std::uint8_t>& b, std::size_t from, std::size_t to) const {
  std::uint8_t c = 0;
  for (std::size_t i = from; i < to; ++i) c = table_[c ^ b[i]];
  return c;
}

std::vector<FcFrame> FcMspDecoder::push(const std::vector<std::uint8_t>& bytes, std::uint64_t t_us) {
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  std::vector<FcFrame> out;
  for (;;) {
    std::size_t start = 0;
    while (start < buf_.size() && buf_[start] != '$') ++start;
    garbage += start;
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(start));
    if (buf_.size() < 3) return out;
    const std::uint8_t proto = buf_[1];
    FcFrame f;
    f.dir = static_cast<char>(buf_[2]);
    f.t_us = t_us;
    std::size_t len = 0;
    bool ok = false;
    if (proto == 'M') {
      if (buf_.size() < 6) return out;
      const std::size_t n = buf_[3];
      len = 6 + n;
      if (buf_.size() < len) return out;
      std::uint8_t x = 0;
      for (std::size_t i = 3; i < len - 1; ++i) x ^= buf_[i];
      ok = x == buf_[len - 1];
      f.cmd = buf_[4];
      f.payload.assign(buf_.begin() + 5, buf_.begin() + static_cast<std::ptrdiff_t>(5 + n));
      if (ok && f.cmd == 255) {  // v2 inside
        const auto& p = f.payload;
        ok = p.size() >= 6 && static_cast<std::size_t>(p[3] | (p[4] << 8)) + 6 == p.size() &&
             crc(p, 0, p.size() - 1) == p.back();
        if (ok) {
          f.proto = 'W';
          f.flag = p[0];
          f.cmd = static_cast<std::uint16_t>(p[1] | (p[2] << 8));
          f.payload = std::vector<std::uint8_t>(p.begin() + 5, p.end() - 1);
        }
      }
    } else if (proto == 'X') {
      if (buf_.size() < 9) return out;
      const std::size_t n = static_cast<std::size_t>(buf_[6] | (buf_[7] << 8));
      // Bound the length as Betaflight's 192-byte input buffer does.
      if (n > 192) {
        len = 1;
      } else {
        len = 9 + n;
        if (buf_.size() < len) return out;
        ok = crc(buf_, 3, len - 1) == buf_[len - 1];
        f.proto = 'X';
        f.flag = buf_[3];
        f.cmd = static_cast<std::uint16_t>(buf_[4] | (buf_[5] << 8));
        f.payload.assign(buf_.begin() + 8, buf_.begin() + static_cast<std::ptrdiff_t>(8 + n));
      }
    } else {
      len = 1;
    }
    if (ok) {
      out.push_back(f);
    } else {
      garbage += len;
      ++bad_frames;
    }
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(len));
  }
}

std::vector<std::uint8_t> fc_encode(const FcMspDecoder& d, char proto, char dir, std::uint16_t cmd,
                                    const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> v2;
  if (proto != 'M') {
    v2 = {0, static_cast<std::uint8_t>(cmd), static_cast<std::uint8_t>(cmd >> 8),
          static_cast<std::uint8_t>(payload.size()), static_cast<std::uint8_t>(payload.size() >> 8)};
    for (const std::uint8_t b : payload) v2.push_back(b);
    v2.push_back(d.crc(v2, 0, v2.size()));
  }
  // push_back only: GCC 12's -Warray-bounds misfires on vector::insert here.
  std::vector<std::uint8_t> f;
  f.push_back('$');
  f.push_back(static_cast<std::uint8_t>(proto == 'X' ? 'X' : 'M'));
  f.push_back(static_cast<std::uint8_t>(dir));
  if (proto == 'X') {
    for (const std::uint8_t b : v2) f.push_back(b);
    return f;
  }
  const std::vector<std::uint8_t>& body = proto == 'W' ? v2 : payload;
  f.push_back(static_cast<std::uint8_t>(body.size()));
  f.push_back(static_cast<std::uint8_t>(proto == 'W' ? 255 : cmd));
  for (const std::uint8_t b : body) f.push_back(b);
  std::uint8_t x = 0;
  for (std::size_t i = 3; i < f.size(); ++i) x ^= f[i];
  f.push_back(x);
  return f;
}

std::optional<ChannelMap> parse_channel_map(std::string_view letters) {
  if (letters.size() != 4) return std::nullopt;
  ChannelMap m{};
  unsigned seen = 0;
  for (std::size_t raw = 0; raw < 4; ++raw) {
    std::size_t fn = 0;
    switch (letters[raw]) {
      case 'A':
        fn = 0;
        break;
      case 'E':
        fn = 1;
        break;
      case 'R':
        fn = 2;
        break;
      case 'T':
        fn = 3;
        break;
      default:
        return std::nullopt;
    }
    if ((seen & (1U << fn)) != 0U) return std::nullopt;
    seen |= 1U << fn;
    m[fn] = static_cast<std::uint8_t>(raw);
  }
  return m;
}

FcModel::FcModel(hal::emulated::EmulatedSerialPort& port, const FcModelConfig& config)
    : bf_override_mask_set(config.bf_override_mask_set), port_(port), config_(config) {}

FcModel::FcModel(hal::emulated::EmulatedSerialPort& port, FcKind kind)
    : FcModel(port, [kind] {
        FcModelConfig c;
        c.kind = kind;
        return c;
      }()) {}

void FcModel::set_override_switch(bool on) {
  pilot_internal[config_.override_switch_channel] = on ? 1800 : 1000;
}

bool FcModel::override_switch_on() const {
  return config_.receiver == FcReceiver::kPilotWithOverride && box_listed() &&
         pilot_internal[config_.override_switch_channel] >= config_.override_switch_on_us;
}

bool FcModel::box_listed() const {
  return config_.kind == FcKind::kInav || bf_override_mask_set;
}

std::uint32_t FcModel::internal_mask() const {
  const bool bf = config_.kind == FcKind::kBetaflight;
  const std::uint32_t mask = config_.override_mask != 0 ? config_.override_mask : (bf ? 11U : 7U);
  if (!bf) return mask;
  // Betaflight counts raw positions: move the first four through the map.
  std::uint32_t internal = mask & ~0xFU;
  for (std::size_t fn = 0; fn < 4; ++fn) {
    if ((mask & (1U << config_.channel_map[fn])) != 0U) internal |= 1U << fn;
  }
  return internal;
}

void FcModel::tick(std::uint64_t now_us) {
  if (now_us < last_us_) return;  // time never runs backwards here
  const std::uint64_t dt = now_us - last_us_;
  last_us_ = now_us;
  // Received bytes: one per 10 bit times.
  rx_bit_credit_ += dt * config_.baud;
  const auto n = static_cast<std::size_t>(rx_bit_credit_ / kBitUs);
  rx_bit_credit_ -= static_cast<std::uint64_t>(n) * kBitUs;
  if (n > 0) {
    for (auto& f : decoder.push(port_.take_tx(n), now_us)) {
      arrived.push_back(f);
      queue_.push_back(f);
    }
  }
  if (queue_.size() > max_backlog) {
    max_backlog = queue_.size();
    max_backlog_us = now_us;
  }
  if (now_us >= next_task_us_) {
    next_task_us_ = now_us + config_.serial_task_period_us;
    if (!queue_.empty()) {
      handle(queue_.front(), now_us);
      queue_.pop_front();
    }
  }
  while (!out_.empty() && out_.front().first <= now_us) {
    for (const std::uint8_t b : out_.front().second) wire_out_.push_back(b);
    out_.pop_front();
  }
  // Reply bytes leave at the line rate too.
  if (wire_out_.empty()) {
    tx_bit_credit_ = 0;
  } else {
    tx_bit_credit_ += dt * config_.baud;
    std::vector<std::uint8_t> bytes;
    while (!wire_out_.empty() && tx_bit_credit_ >= kBitUs) {
      bytes.push_back(wire_out_.front());
      wire_out_.pop_front();
      tx_bit_credit_ -= kBitUs;
    }
    if (!bytes.empty()) port_.inject_rx(bytes);
  }
}

std::vector<FcFrame> FcModel::arrived_cmd(std::uint16_t cmd) const {
  std::vector<FcFrame> r;
  for (const auto& f : arrived) {
    if (f.cmd == cmd) r.push_back(f);
  }
  return r;
}

bool FcModel::msp_in_control(std::uint64_t now_us) const {
  if (!override_switch_on() || !have_msp_) return false;
  const std::uint64_t age = now_us - last_msp_us_;
  if (config_.kind == FcKind::kBetaflight) return age <= config_.bf_msp_timeout_us;
  return inav_accepting_ && age <= config_.inav_hold_us;
}

std::vector<std::uint16_t> FcModel::internal_rc(std::uint64_t now_us) const {
  if (config_.receiver == FcReceiver::kNone) return {};
  std::vector<std::uint16_t> rc(pilot_internal.begin(), pilot_internal.end());
  if (!msp_in_control(now_us)) return rc;
  const std::uint32_t mask = internal_mask() & ~(1U << config_.override_switch_channel);
  for (std::size_t i = 0; i < rc.size(); ++i) {
    if ((mask & (1U << i)) == 0U) continue;
    const std::size_t raw = i < 4 ? config_.channel_map[i] : i;
    if (raw < msp_raw_.size()) rc[i] = msp_raw_[raw];
  }
  return rc;
}

void FcModel::take_msp_values(const FcFrame& f, std::uint64_t now_us) {
  msp_raw_.clear();
  for (std::size_t i = 0; i + 1 < f.payload.size(); i += 2) {
    msp_raw_.push_back(static_cast<std::uint16_t>(f.payload[i] | (f.payload[i + 1] << 8)));
  }
  if (config_.kind == FcKind::kInav) {
    const std::uint64_t gap = now_us - last_msp_us_;
    if (inav_accepting_ && gap > config_.inav_hold_us) inav_accepting_ = false;
    if (!inav_accepting_) {
      if (!have_msp_ || gap > config_.inav_gap_us) inav_streak_start_us_ = now_us;
      inav_accepting_ = now_us - inav_streak_start_us_ >= config_.inav_recovery_us;
    }
  }
  have_msp_ = true;
  last_msp_us_ = now_us;
}

void FcModel::reply(const FcFrame& req, char dir, const std::vector<std::uint8_t>& payload, std::uint64_t now_us) {
  if (dir == '!') ++error_replies;
  // iNav honours the v2 "don't reply" flag; Betaflight ignores it.
  if (config_.kind == FcKind::kInav && req.proto != 'M' && (req.flag & 1U) != 0U) return;
  out_.emplace_back(now_us + reply_delay_us, fc_encode(decoder, req.proto, dir, req.cmd, payload));
}

void FcModel::handle(const FcFrame& f, std::uint64_t now_us) {
  handled.push_back(f);
  ++count_;
  if (drop_every != 0 && count_ % drop_every == 0) return;
  const bool bf = config_.kind == FcKind::kBetaflight;
  const std::size_t max_channels = bf ? config_.bf_max_channels : config_.inav_max_channels;
  const bool too_many = f.cmd == kSetRawRc && f.payload.size() > 2 * max_channels;
  if (f.cmd == kSetRawRc && !too_many) take_msp_values(f, now_us);  // taken whether or not they are used
  if (silent) return;
  if (error_for.count(f.cmd) != 0 || too_many) {
    reply(f, '!', {}, now_us);
    return;
  }
  switch (f.cmd) {
    case kApiVersion:
      reply(f, '>', bf ? std::vector<std::uint8_t>{0x00, 0x01, 0x31} : std::vector<std::uint8_t>{0x00, 0x02, 0x05},
            now_us);
      return;
    case kFcVariant:
      reply(f, '>', bf ? std::vector<std::uint8_t>{'B', 'T', 'F', 'L'} : std::vector<std::uint8_t>{'I', 'N', 'A', 'V'},
            now_us);
      return;
    case kFcVersion: {
      if (!bf) {
        reply(f, '>', {9, 1, 0}, now_us);
        return;
      }
      // Year-based version and a string: 19 bytes (docs/msp.md).
      const char* s = "2026.12.0-alpha";
      std::vector<std::uint8_t> p = {26, 12, 0, 15};
      for (const char* c = s; *c != '\0'; ++c) p.push_back(static_cast<std::uint8_t>(*c));
      reply(f, '>', p, now_us);
      return;
    }
    case kBoxIds: {
      std::vector<std::uint8_t> p = {0, 1, 2, 3, 5, 6, 7, 13, 19, 26, 27, 28, 30, 31, 35, 36, 39, 40, 41};
      static_assert(kOverrideBoxPosition == 19);
      if (box_listed()) p.push_back(50);
      p.push_back(53);
      reply(f, '>', p, now_us);
      return;
    }
    case kStatus: {  // cycle time, i2c errors, sensors, mode flags (bit = position in BOXIDS), profile
      std::uint32_t flags = 1U << 0U;  // box 0 (ARM) listed first
      if (override_switch_on()) flags |= 1U << kOverrideBoxPosition;
      std::vector<std::uint8_t> p = {0xD0, 0x07, 0, 0, 0x23, 0};
      for (unsigned i = 0; i < 4; ++i) p.push_back(static_cast<std::uint8_t>(flags >> (8U * i)));
      p.push_back(0);
      reply(f, '>', p, now_us);
      return;
    }
    case kRc: {
      std::vector<std::uint8_t> p;
      for (const std::uint16_t v : internal_rc(now_us)) put16(p, v);
      reply(f, '>', p, now_us);
      return;
    }
    case kAttitude: {
      std::vector<std::uint8_t> p;
      put16(p, rounded(attitude.roll_deg * 10.0));
      put16(p, rounded(attitude.pitch_deg * 10.0));
      double h = std::fmod(attitude.heading_deg, 360.0);
      if (h < 0.0) h += 360.0;
      put16(p, rounded(h) % 360);
      reply(f, '>', p, now_us);
      return;
    }
    case kAltitude: {  // iNav appends a baro altitude
      std::vector<std::uint8_t> p;
      put32(p, rounded(attitude.altitude_m * 100.0));
      put16(p, rounded(attitude.vario_mps * 100.0));
      if (!bf) put32(p, rounded(attitude.altitude_m * 100.0));
      reply(f, '>', p, now_us);
      return;
    }
    case kSetRawRc:
      reply(f, '>', {}, now_us);
      return;
    case kSensorRangefinder:
      if (!bf) return;  // iNav: sensor messages get no reply
      reply(f, '!', {}, now_us);
      return;
    default:
      reply(f, '!', {}, now_us);
      return;
  }
}

}  // namespace radavoid::sim
