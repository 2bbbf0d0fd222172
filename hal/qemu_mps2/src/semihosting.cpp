#include "hal/qemu_mps2/semihosting.hpp"

namespace radavoid::hal::qemu_mps2 {
namespace {

// Operation numbers and the exit reason from ARM's semihosting specification.
constexpr std::uint32_t kSysOpen = 0x01U;
constexpr std::uint32_t kSysClose = 0x02U;
constexpr std::uint32_t kSysWrite = 0x05U;
constexpr std::uint32_t kSysRead = 0x06U;
constexpr std::uint32_t kSysWrite0 = 0x04U;
constexpr std::uint32_t kSysExitExtended = 0x20U;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026U;

std::uint32_t semihost_call(std::uint32_t operation, const void* argument) noexcept {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void semihost_write0(const char* text) noexcept {
  (void)semihost_call(kSysWrite0, text);
}

int semihost_open(const char* path, SemihostOpenMode mode) noexcept {
  std::uint32_t length = 0;
  while (path[length] != '\0') ++length;
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(path)),
                                  static_cast<std::uint32_t>(mode), length};
  return static_cast<int>(semihost_call(kSysOpen, block));
}

std::size_t semihost_read(int handle, std::span<std::uint8_t> out) noexcept {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(out.data())),
                                  static_cast<std::uint32_t>(out.size())};
  // The call returns the number of bytes NOT read.
  const std::uint32_t left = semihost_call(kSysRead, block);
  return left <= out.size() ? out.size() - left : 0U;
}

bool semihost_write(int handle, std::span<const std::uint8_t> bytes) noexcept {
  const std::uint32_t block[3] = {static_cast<std::uint32_t>(handle),
                                  static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(bytes.data())),
                                  static_cast<std::uint32_t>(bytes.size())};
  return semihost_call(kSysWrite, block) == 0U;  // bytes NOT written
}

void semihost_close(int handle) noexcept {
  const std::uint32_t block[1] = {static_cast<std::uint32_t>(handle)};
  (void)semihost_call(kSysClose, block);
}

void semihost_exit(int status) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
  (void)semihost_call(kSysExitExtended, block);
  for (;;) {
    asm volatile("wfi");
  }
}

}  // namespace radavoid::hal::qemu_mps2
