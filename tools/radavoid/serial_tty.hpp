#pragma once
/// @file
/// Opening a serial device (a USB-serial adapter, the board's CDC port, or a
/// pseudo-terminal in tests) raw, 8N1, at a standard baud rate.

#include <string>

namespace radavoid::tools {

/// Returns a file descriptor, or -1 with `error` naming the device and the
/// reason. Read-only unless `read_write` (the configuration client).
int open_serial(const std::string& path, unsigned long baud, std::string& error, bool read_write = false);

/// True when `baud` is one of the rates termios can set.
bool is_supported_baud(unsigned long baud);

}  // namespace radavoid::tools
