#pragma once
/// @file
/// Invariant checks. RADAVOID_ASSERT is for broken invariants only (a bug),
/// never for bad input or environmental faults: those are Status values and
/// counters. The handler is provided once per platform:
///  - host: prints file and line and aborts (tests see the death);
///  - QEMU: prints and exits with a failing semihosting status;
///  - XMC4700: records the fault in no-init RAM and stops all output.

namespace radavoid {
[[noreturn]] void assert_failed(const char* file, int line, const char* expression) noexcept;
}  // namespace radavoid

#define RADAVOID_ASSERT(expr) ((expr) ? static_cast<void>(0) : ::radavoid::assert_failed(__FILE__, __LINE__, #expr))
