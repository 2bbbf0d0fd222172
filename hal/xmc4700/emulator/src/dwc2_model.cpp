#include "hal/xmc4700/emulator/dwc2_model.hpp"

#include <algorithm>

namespace radavoid::hal::xmc4700::emulator {
namespace {

// Own offsets (DWC2 / XMC4700 USB0 register map), deliberately not the
// driver's constants, so a wrong address in the driver shows here.
constexpr std::uintptr_t kBase = 0x50040000U;
constexpr std::uintptr_t kGotgctl = kBase + 0x000U;
constexpr std::uintptr_t kGotgint = kBase + 0x004U;
constexpr std::uintptr_t kGrstctl = kBase + 0x010U;
constexpr std::uintptr_t kGintsts = kBase + 0x014U;
constexpr std::uintptr_t kGintmsk = kBase + 0x018U;
constexpr std::uintptr_t kGrxstsr = kBase + 0x01CU;
constexpr std::uintptr_t kGrxstsp = kBase + 0x020U;
constexpr std::uintptr_t kGrxfsiz = kBase + 0x024U;
constexpr std::uintptr_t kGnptxfsiz = kBase + 0x028U;
constexpr std::uintptr_t kGhwcfg3 = kBase + 0x04CU;
constexpr std::uintptr_t kDieptxf1 = kBase + 0x104U;
constexpr std::uintptr_t kDcfg = kBase + 0x800U;
constexpr std::uintptr_t kDctl = kBase + 0x804U;
constexpr std::uintptr_t kDsts = kBase + 0x808U;
constexpr std::uintptr_t kDiepmsk = kBase + 0x810U;
constexpr std::uintptr_t kDoepmsk = kBase + 0x814U;
constexpr std::uintptr_t kDaint = kBase + 0x818U;
constexpr std::uintptr_t kDaintmsk = kBase + 0x81CU;
constexpr std::uintptr_t kInEp = kBase + 0x900U;
constexpr std::uintptr_t kOutEp = kBase + 0xB00U;
constexpr std::uintptr_t kFifo = kBase + 0x1000U;
constexpr std::uintptr_t kFifoEnd = kBase + 0x8000U;

constexpr std::uint32_t kEpEna = 1U << 31;
constexpr std::uint32_t kEpDis = 1U << 30;
constexpr std::uint32_t kSetD1 = 1U << 29;
constexpr std::uint32_t kSetD0 = 1U << 28;
constexpr std::uint32_t kSnak = 1U << 27;
constexpr std::uint32_t kCnak = 1U << 26;
constexpr std::uint32_t kStall = 1U << 21;
constexpr std::uint32_t kActive = 1U << 15;
constexpr std::uint32_t kActionBits = kEpDis | kSetD1 | kSetD0 | kSnak | kCnak;

std::uintptr_t epctl(bool in, unsigned n) {
  return (in ? kInEp : kOutEp) + n * 0x20U;
}
std::uintptr_t epint(bool in, unsigned n) {
  return epctl(in, n) + 0x08U;
}
std::uintptr_t eptsiz(bool in, unsigned n) {
  return epctl(in, n) + 0x10U;
}
std::uintptr_t dtxfsts(unsigned n) {
  return kInEp + 0x18U + n * 0x20U;
}

std::uint32_t mps(const RegisterFile& rf, bool in, unsigned ep) {
  if (ep == 0U) {
    static constexpr std::array<std::uint32_t, 4> kEp0 = {64, 32, 16, 8};
    return kEp0[rf.peek(epctl(true, 0)) & 3U];
  }
  return rf.peek(epctl(in, ep)) & 0x7FFU;
}

std::vector<std::uint32_t> pack(std::span<const std::uint8_t> bytes) {
  std::vector<std::uint32_t> words((bytes.size() + 3U) / 4U, 0U);
  for (std::size_t i = 0; i < bytes.size(); ++i)
    words[i / 4U] |= static_cast<std::uint32_t>(bytes[i]) << (8U * (i % 4U));
  return words;
}

}  // namespace

Dwc2Model::Dwc2Model(RegisterFile& rf, std::uint32_t fifo_ram_words) : rf_(rf), fifo_ram_words_(fifo_ram_words) {
  rf_.read_hook = [this](std::uintptr_t a) { return on_read(a); };
  rf_.write_hook = [this](std::uintptr_t a, std::uint32_t v) { return on_write(a, v); };
  reset_core();
}

Dwc2Model::~Dwc2Model() {
  rf_.read_hook = nullptr;
  rf_.write_hook = nullptr;
}

void Dwc2Model::reset_core() {
  events_ = 0;
  gotgint_ = 0;
  diepint_.fill(0);
  doepint_.fill(0);
  in_nak_.fill(false);
  out_nak_.fill(false);
  rx_.clear();
  popped_words_.clear();
  for (auto& q : tx_) q.clear();
  for (unsigned n = 0; n < kEndpoints; ++n) {
    rf_.poke(epctl(true, n), n == 0U ? kActive : 0U);
    rf_.poke(epctl(false, n), n == 0U ? kActive : 0U);
    rf_.poke(eptsiz(true, n), 0U);
    rf_.poke(eptsiz(false, n), 0U);
  }
  rf_.poke(kDcfg, 0U);
  rf_.poke(kDctl, 1U << 1);  // soft-disconnected
  rf_.poke(kGintmsk, 0U);
}

std::uint32_t Dwc2Model::rx_used_words() const {
  std::uint32_t n = static_cast<std::uint32_t>(popped_words_.size());
  for (const RxEntry& e : rx_) n += 1U + static_cast<std::uint32_t>(e.words.size());
  return n;
}

std::uint32_t Dwc2Model::rx_fifo_depth() const {
  return rf_.peek(kGrxfsiz) & 0xFFFFU;
}

std::uint32_t Dwc2Model::tx_fifo_depth(unsigned ep) const {
  const std::uint32_t v = ep == 0U ? rf_.peek(kGnptxfsiz) : rf_.peek(kDieptxf1 + (ep - 1U) * 4U);
  return v >> 16U;
}

std::uint32_t Dwc2Model::daint() const {
  std::uint32_t d = 0;
  for (unsigned n = 0; n < kEndpoints; ++n) {
    if ((diepint_[n] & rf_.peek(kDiepmsk)) != 0U) d |= 1U << n;
    if ((doepint_[n] & rf_.peek(kDoepmsk)) != 0U) d |= 1U << (16U + n);
  }
  return d;
}

std::uint32_t Dwc2Model::gintsts() const {
  std::uint32_t s = events_;
  if (!rx_.empty()) s |= 1U << 4;
  if (gotgint_ != 0U) s |= 1U << 2;
  const std::uint32_t d = daint() & rf_.peek(kDaintmsk);
  if ((d & 0xFFFFU) != 0U) s |= 1U << 18;
  if ((d >> 16U) != 0U) s |= 1U << 19;
  return s;
}

std::optional<std::uint32_t> Dwc2Model::on_read(std::uintptr_t a) {
  if (a == kGrstctl) return 1U << 31;  // AHB idle; reset and flush bits have cleared
  if (a == kGintsts) return gintsts();
  if (a == kGotgint) return gotgint_;
  if (a == kGotgctl) return session_valid_ ? (1U << 19) : 0U;
  if (a == kGhwcfg3) return fifo_ram_words_ << 16U;
  if (a == kDaint) return daint();
  if (a == kDsts) return 3U << 1;  // enumerated at full speed (48 MHz PHY clock)
  if (a == kGrxstsr || a == kGrxstsp) {
    if (rx_.empty()) {
      ++rx_underflows;
      return 0U;
    }
    const std::uint32_t status = rx_.front().status;
    if (a == kGrxstsp) {
      RxEntry e = rx_.front();
      rx_.pop_front();
      if (!popped_words_.empty()) ++rx_underflows;  // previous entry's data not read out: out of step
      popped_words_.assign(e.words.begin(), e.words.end());
      if (e.kind == RxEntry::Kind::kSetupDone) doepint_[0] |= 1U << 3;
      if (e.kind == RxEntry::Kind::kOutDone) doepint_[e.ep] |= 1U << 0;
    }
    return status;
  }
  if (a >= kFifo && a < kFifoEnd) {
    if (popped_words_.empty()) {
      ++rx_underflows;
      return 0U;
    }
    const std::uint32_t w = popped_words_.front();
    popped_words_.pop_front();
    return w;
  }
  for (unsigned n = 0; n < kEndpoints; ++n) {
    if (a == epint(true, n)) return diepint_[n];
    if (a == epint(false, n)) return doepint_[n];
    if (a == dtxfsts(n)) {
      const std::uint32_t depth = tx_fifo_depth(n);
      const auto used = static_cast<std::uint32_t>(tx_[n].size());
      return depth > used ? depth - used : 0U;
    }
    if (a == epctl(true, n)) return rf_.peek(a) | (in_nak_[n] ? (1U << 17) : 0U);
    if (a == epctl(false, n)) return rf_.peek(a) | (out_nak_[n] ? (1U << 17) : 0U);
  }
  return std::nullopt;
}

bool Dwc2Model::on_write(std::uintptr_t a, std::uint32_t v) {
  if (a == kGrstctl) {
    if ((v & 1U) != 0U) {
      ++core_resets;
      reset_core();
    }
    if ((v & (1U << 5)) != 0U) {  // TX FIFO flush: TxFNum 0x10 = all
      const unsigned num = (v >> 6) & 0x1FU;
      for (unsigned n = 0; n < kEndpoints; ++n) {
        if (num == 0x10U || num == n) tx_[n].clear();
      }
    }
    if ((v & (1U << 4)) != 0U) {
      rx_.clear();
      popped_words_.clear();
    }
    return true;
  }
  if (a == kGintsts) {
    events_ &= ~v;
    return true;
  }
  if (a == kGotgint) {
    gotgint_ &= ~v;
    return true;
  }
  if (a >= kFifo && a < kFifoEnd) {
    const auto n = static_cast<unsigned>((a - kFifo) / 0x1000U);
    if (n >= kEndpoints || tx_[n].size() >= tx_fifo_depth(n)) {
      ++tx_overflows;
    } else {
      tx_[n].push_back(v);
    }
    return true;
  }
  for (unsigned n = 0; n < kEndpoints; ++n) {
    if (a == epint(true, n)) {
      diepint_[n] &= ~v;
      return true;
    }
    if (a == epint(false, n)) {
      doepint_[n] &= ~v;
      return true;
    }
    for (const bool in : {true, false}) {
      if (a != epctl(in, n)) continue;
      auto& nak = in ? in_nak_[n] : out_nak_[n];
      if ((v & kSnak) != 0U) nak = true;
      if ((v & kCnak) != 0U) nak = false;
      std::uint32_t stored = v & ~(kActionBits | (1U << 17));
      if (n == 0U) stored |= kActive;  // EP0 is always active
      if ((v & kEpDis) != 0U && (v & kEpEna) != 0U) {
        stored &= ~kEpEna;
        (in ? diepint_[n] : doepint_[n]) |= 1U << 1;  // endpoint disabled
      }
      rf_.poke(a, stored);
      return true;
    }
  }
  return false;
}

void Dwc2Model::plug() {
  session_valid_ = true;
  events_ |= 1U << 30;
}

void Dwc2Model::unplug() {
  session_valid_ = false;
  gotgint_ |= 1U << 2;
  rx_.clear();
  popped_words_.clear();
}

void Dwc2Model::bus_reset() {
  // The host addresses the device at 0 again; the core reports reset, then enumeration done.
  events_ |= (1U << 12) | (1U << 13);
}

void Dwc2Model::suspend() {
  events_ |= 1U << 11;
}
void Dwc2Model::resume() {
  events_ |= 1U << 31;
}

bool Dwc2Model::pulled_up() const {
  return session_valid_ && (rf_.peek(kDctl) & (1U << 1)) == 0U;
}

std::uint8_t Dwc2Model::address() const {
  return static_cast<std::uint8_t>((rf_.peek(kDcfg) >> 4) & 0x7FU);
}

bool Dwc2Model::setup(std::span<const std::uint8_t, 8> packet) {
  if (!pulled_up()) return false;
  if (rx_used_words() + 3U + 1U > rx_fifo_depth()) return false;
  // A SETUP clears STALL on EP0 in both directions.
  rf_.poke(epctl(true, 0), rf_.peek(epctl(true, 0)) & ~kStall);
  rf_.poke(epctl(false, 0), rf_.peek(epctl(false, 0)) & ~kStall);
  tx_[0].clear();
  rx_.push_back(RxEntry{(6U << 17) | (8U << 4), pack(packet), RxEntry::Kind::kData, 0});
  rx_.push_back(RxEntry{4U << 17, {}, RxEntry::Kind::kSetupDone, 0});
  return true;
}

Dwc2Model::InResult Dwc2Model::in(unsigned ep) {
  InResult r;
  if (!pulled_up() || ep >= kEndpoints) return r;
  const std::uint32_t ctl = rf_.peek(epctl(true, ep));
  if ((ctl & kStall) != 0U) {
    r.handshake = Handshake::kStall;
    return r;
  }
  if ((ctl & kActive) == 0U || (ctl & kEpEna) == 0U || in_nak_[ep]) return r;
  const std::uint32_t tsiz = rf_.peek(eptsiz(true, ep));
  std::uint32_t size = tsiz & 0x7FFFFU;
  std::uint32_t packets = (tsiz >> 19) & 0x3FFU;
  if (packets == 0U) return r;
  const std::uint32_t n = std::min(size, mps(rf_, true, ep));
  const std::uint32_t words = (n + 3U) / 4U;
  if (tx_[ep].size() < words) return r;  // FIFO underrun: the core NAKs until the data is there
  for (std::uint32_t i = 0; i < words; ++i) {
    const std::uint32_t w = tx_[ep].front();
    tx_[ep].pop_front();
    for (std::uint32_t k = 0; k < 4U && 4U * i + k < n; ++k) r.data.push_back(static_cast<std::uint8_t>(w >> (8U * k)));
  }
  size -= n;
  packets -= 1U;
  rf_.poke(eptsiz(true, ep), (tsiz & ~0x1FFFFFFFU) | (packets << 19) | size);
  if (packets == 0U) {
    rf_.poke(epctl(true, ep), ctl & ~kEpEna);
    diepint_[ep] |= 1U << 0;  // transfer complete
  }
  r.handshake = Handshake::kAck;
  return r;
}

Dwc2Model::Handshake Dwc2Model::out(unsigned ep, std::span<const std::uint8_t> data) {
  if (!pulled_up() || ep >= kEndpoints) return Handshake::kNak;
  const std::uint32_t ctl = rf_.peek(epctl(false, ep));
  if ((ctl & kStall) != 0U) return Handshake::kStall;
  if ((ctl & kActive) == 0U || (ctl & kEpEna) == 0U || out_nak_[ep]) return Handshake::kNak;
  const std::uint32_t tsiz = rf_.peek(eptsiz(false, ep));
  std::uint32_t size = tsiz & 0x7FFFFU;
  std::uint32_t packets = (tsiz >> 19) & 0x3FFU;
  const auto n = static_cast<std::uint32_t>(data.size());
  const std::uint32_t max = mps(rf_, false, ep == 0U ? 0U : ep);
  if (packets == 0U || n > max) return Handshake::kNak;
  const std::uint32_t words = (n + 3U) / 4U;
  if (rx_used_words() + 1U + words + 1U > rx_fifo_depth()) return Handshake::kNak;  // RX FIFO full
  rx_.push_back(RxEntry{(2U << 17) | (n << 4) | ep, pack(data), RxEntry::Kind::kData, ep});
  size = size > n ? size - n : 0U;
  packets -= 1U;
  rf_.poke(eptsiz(false, ep), (tsiz & ~0x1FFFFFFFU) | (packets << 19) | size);
  if (packets == 0U || n < max || size == 0U) {
    rx_.push_back(RxEntry{(3U << 17) | ep, {}, RxEntry::Kind::kOutDone, ep});
    rf_.poke(epctl(false, ep), ctl & ~kEpEna);
  }
  return Handshake::kAck;
}

std::string Dwc2Model::fifo_layout_error() const {
  struct Region {
    std::uint32_t start, depth;
    std::string name;
  };
  std::vector<Region> regions;
  regions.push_back({0U, rx_fifo_depth(), "rx"});
  for (unsigned n = 0; n < kEndpoints; ++n) {
    const std::uint32_t v = n == 0U ? rf_.peek(kGnptxfsiz) : rf_.peek(kDieptxf1 + (n - 1U) * 4U);
    const std::uint32_t depth = v >> 16U;
    const bool used = n == 0U || (rf_.peek(epctl(true, n)) & kActive) != 0U;
    if (depth == 0U) {
      if (used) return "tx" + std::to_string(n) + " in use with no FIFO";
      continue;
    }
    if (depth < 16U) return "tx" + std::to_string(n) + " below the 16-word minimum";
    regions.push_back({v & 0xFFFFU, depth, "tx" + std::to_string(n)});
  }
  if (regions[0].depth < 16U) return "rx below 16 words";
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (regions[i].start + regions[i].depth > fifo_ram_words_) return regions[i].name + " beyond the FIFO RAM";
    for (std::size_t j = i + 1; j < regions.size(); ++j) {
      const bool disjoint = regions[i].start + regions[i].depth <= regions[j].start ||
                            regions[j].start + regions[j].depth <= regions[i].start;
      if (!disjoint) return regions[i].name + " overlaps " + regions[j].name;
    }
  }
  return {};
}

}  // namespace radavoid::hal::xmc4700::emulator
