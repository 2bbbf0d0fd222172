#include "hal/qemu_mps2/console.hpp"

#include <array>

#include "common/text_writer.hpp"
#include "hal/qemu_mps2/semihosting.hpp"

namespace radavoid::hal::qemu_mps2 {
namespace {

template <class Format>
void write_formatted(Format&& format) noexcept {
  std::array<char, 32> buf{};
  TextWriter w(buf);
  format(w);
  semihost_write0(buf.data());
}

}  // namespace

Console& console() noexcept {
  static Console instance;
  return instance;
}

Console& Console::operator<<(const char* text) noexcept {
  semihost_write0(text);
  return *this;
}

Console& Console::operator<<(std::uint64_t value) noexcept {
  write_formatted([value](TextWriter& w) { w.u64(value); });
  return *this;
}

Console& Console::operator<<(std::uint32_t value) noexcept {
  return *this << static_cast<std::uint64_t>(value);
}

Console& Console::operator<<(std::int32_t value) noexcept {
  write_formatted([value](TextWriter& w) { w.i64(value); });
  return *this;
}

Console& Console::operator<<(float value) noexcept {
  write_formatted([value](TextWriter& w) { w.f32(value, 7); });
  return *this;
}

}  // namespace radavoid::hal::qemu_mps2
