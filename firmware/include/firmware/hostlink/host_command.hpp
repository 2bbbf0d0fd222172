#pragma once
/// @file
/// The host link's command channel: configuration get / set / save /
/// defaults, the health query and the raw-frame recording switch, over the
/// same port as the log stream (the board's USB CDC port, or any
/// hal::SerialPort).
///
/// Both directions use the log stream's framing, so nothing on the port can
/// be mistaken for anything else: every frame is COBS(payload ++ CRC-16)
/// 0x00 (firmware/log/log_records.hpp), and the payload's first two bytes
/// say what it is.
///   host -> board, a command:
///     u8 version (1), u8 type 0x80, u16 request id (LE), n x char (the text)
///   board -> host, the reply: a log record of type 7 (kReply) carrying the
///     request id, a CommandStatus and one line of text.
/// The host -> board direction carries nothing but commands; a frame with a
/// bad CRC, bad COBS, another version or type, or more than
/// kMaxHostCommandChars of text is counted and ignored (no reply: the host
/// retries after its time-out).
///
/// Command texts (one per frame, words separated by spaces):
///   get KEY                 "KEY = VALUE"
///   set KEY = VALUE         the file parser's rules for the key and then the
///   set KEY VALUE           rules joining keys; applied by re-initialising
///                           (Application: no command to the FC meanwhile)
///   defaults                every key back to its default (not saved)
///   save                    the running configuration into the flash store
///   health | status         the health counters, "name=value" pairs
///   record on | record off  the raw-frame recording mode

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "common/capacities.hpp"
#include "firmware/log/cobs.hpp"

namespace radavoid::fw::hostlink {

inline constexpr std::uint8_t kCommandVersion = 1;
inline constexpr std::uint8_t kCommandType = 0x80;
inline constexpr std::size_t kCommandHeaderBytes = 4;
/// A whole command frame on the wire, delimiter included.
inline constexpr std::size_t kMaxCommandFrameBytes =
    log::cobs_max_encoded_size(kCommandHeaderBytes + kMaxHostCommandChars + 2U) + 1U;

/// The status of a reply (its u8 on the wire).
enum class [[nodiscard]] CommandStatus : std::uint8_t{
    kOk = 0,
    kUnknownCommand = 1,  ///< the first word is not a command
    kBadArguments = 2,    ///< the command's words are missing or extra
    kRejected = 3,        ///< the configuration refused the value: the text names the key and its range
    kFlashError = 4,      ///< `save` failed (the previous stored copy is intact)
    kNoStore = 5,         ///< `save` on a board without a configuration store
    kApplyFailed =
        6,  ///< accepted by the rules, refused by a stage or the radar: the previous configuration runs again
};

/// Encodes one command frame (host side, and tests). Returns its length with
/// the delimiter, or 0 when the text is too long or `out` too small.
[[nodiscard]] std::size_t encode_command(std::uint16_t request_id, std::string_view text,
                                         std::span<std::uint8_t> out) noexcept;

struct CommandDecoderStats {
  std::uint32_t commands = 0;    ///< valid command frames
  std::uint32_t bad_frames = 0;  ///< bad CRC or COBS, wrong version or type, empty
  std::uint32_t overlong = 0;    ///< more than kMaxCommandFrameBytes before a delimiter
};

/// Byte-at-a-time decoder of command frames (board side); bounded memory.
class CommandDecoder {
 public:
  /// One byte; true when it completed a valid command (then request_id(), text()).
  bool push(std::uint8_t byte) noexcept;
  [[nodiscard]] std::uint16_t request_id() const noexcept { return request_id_; }
  /// Valid until the next push().
  [[nodiscard]] std::string_view text() const noexcept { return {text_.data(), text_length_}; }
  [[nodiscard]] const CommandDecoderStats& stats() const noexcept { return stats_; }

 private:
  std::array<std::uint8_t, kMaxCommandFrameBytes> frame_{};
  std::size_t length_ = 0;
  bool overlong_ = false;
  std::array<char, kMaxHostCommandChars> text_{};
  std::size_t text_length_ = 0;
  std::uint16_t request_id_ = 0;
  CommandDecoderStats stats_{};
};

/// A command text split into its first word and the rest (spaces trimmed).
struct CommandWords {
  std::string_view verb;
  std::string_view rest;
};
[[nodiscard]] CommandWords split_command(std::string_view text) noexcept;

}  // namespace radavoid::fw::hostlink
