#pragma once
/// @file
/// The session file of a closed-loop run: what, besides the radar frames, the
/// firmware's application took from outside, so that `radavoid replay
/// --session` gives it exactly the same inputs again.
///
/// Text, one event per line after the header `t_us,event,data`:
///   `T,fc,HEX`   bytes the flight controller sent that reached the firmware's
///                port at T us (hex, two digits per byte, in order);
///   `T,frame,`   the next radar frame of the recording was delivered at T us;
///   `T,end,`     the run ended after the main-loop turn at T us (last line).
/// Times never decrease. The firmware itself is deterministic: with the same
/// frames at the same times, the same configuration and the same bytes from
/// the FC, it computes the same detections, tracks and commands.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "hal/emulated/emulated_serial_port.hpp"
#include "rig/fc_side.hpp"

namespace radavoid::tools {

class SessionWriter {
 public:
  SessionWriter() = default;
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;
  ~SessionWriter();
  bool open(const std::string& path, std::string& error);
  void fc_bytes(std::uint64_t t_us, const std::vector<std::uint8_t>& bytes);
  void frame(std::uint64_t t_us);
  /// Writes the end line and closes; false when a write failed.
  bool finish(std::uint64_t t_us, std::string& error);

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
};

struct SessionEvent {
  enum class Kind : std::uint8_t { kFc, kFrame, kEnd };
  std::uint64_t t_us = 0;
  Kind kind = Kind::kFrame;
  std::vector<std::uint8_t> bytes;  ///< kFc only
};

/// Reads a whole session file; false with `error` naming the file, the line
/// and the reason (bad header, unknown event, malformed hex or time, times
/// going back, no end line, anything after it).
bool read_session(const std::string& path, std::vector<SessionEvent>& events, std::string& error);

/// The FC's side of the wire in `radavoid replay --session`: at each turn the
/// session's FC bytes up to that time reach the firmware's port (in order), and
/// what the firmware sent leaves (msp.bin keeps it when recorded).
class SessionFcSide final : public rig::FcSide {
 public:
  SessionFcSide(hal::emulated::EmulatedSerialPort& port, const std::vector<SessionEvent>& events)
      : port_(port), events_(events) {}
  void advance_to(std::uint64_t now_us) override;

 private:
  hal::emulated::EmulatedSerialPort& port_;
  const std::vector<SessionEvent>& events_;
  std::size_t next_ = 0;
};

}  // namespace radavoid::tools
