#pragma once
/// @file
/// ARM semihosting calls answered by QEMU (-semihosting-config enable=on).

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::hal::qemu_mps2 {

/// Writes a NUL-terminated string to QEMU's standard output (SYS_WRITE0).
void semihost_write0(const char* text) noexcept;

/// Ends the emulation with `status` as QEMU's exit status
/// (SYS_EXIT_EXTENDED, reason ADP_Stopped_ApplicationExit).
[[noreturn]] void semihost_exit(int status) noexcept;

/// Host files (QEMU's `target=native` semihosting: paths relative to QEMU's
/// working directory), binary mode.
enum class SemihostOpenMode : std::uint32_t {
  kReadBinary = 1,   ///< "rb"
  kWriteBinary = 5,  ///< "wb": created or truncated
};
/// SYS_OPEN: a handle >= 0, or -1 when the file cannot be opened.
[[nodiscard]] int semihost_open(const char* path, SemihostOpenMode mode) noexcept;
/// SYS_READ: bytes read into `out` (fewer than out.size() only at the end of
/// the file or on an error).
[[nodiscard]] std::size_t semihost_read(int handle, std::span<std::uint8_t> out) noexcept;
/// SYS_WRITE: true when every byte was written.
[[nodiscard]] bool semihost_write(int handle, std::span<const std::uint8_t> bytes) noexcept;
/// SYS_CLOSE.
void semihost_close(int handle) noexcept;

}  // namespace radavoid::hal::qemu_mps2
