#pragma once
/// @file
/// The `ifx-txt` recording format (docs/interfaces.md): the Infineon host
/// library's float dump. ASCII, one value per line, value = ADC code / 4095;
/// frames back to back, each chirp [RX1 I x N][RX1 Q x N][RX2 I x N][RX2 Q x N]
/// (the layout of hal/radar_front_end.hpp). The geometry is not in the file:
/// it comes from the configuration (default 16 x 64).
///
/// The writer prints 9 significant digits, so reading a written file gives
/// back exactly the same codes. The reader accepts any decimal float in
/// [0, 1] (codes are rounded to the nearest), blank lines are an error, a
/// trailing newline is optional.

#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace radavoid::sim {

/// Writes the codes of one frame (any whole frame; codes must be <= 4095).
/// Returns false when a code exceeds 12 bits (nothing is written then) or the stream fails.
[[nodiscard]] bool write_ifx_txt_frame(std::ostream& out, std::span<const std::uint16_t> codes);

enum class [[nodiscard]] IfxTxtStatus : std::uint8_t{
    kOk = 0,
    kEndOfInput,  ///< no value left: the previous frame was the last (not an error)
    kTruncated,   ///< the input ended inside a frame (the partial frame is dropped)
    kMalformed,   ///< a line is not a number (or is NaN/inf), see line()
    kOutOfRange,  ///< a value is outside [0, 1], see line()
};

/// Reads frames of a fixed size from an `ifx-txt` stream, one at a time.
class IfxTxtReader {
 public:
  explicit IfxTxtReader(std::istream& in) noexcept : in_(in) {}
  /// Fills `codes` (one frame: chirps x samples x 4 values) from the next values.
  IfxTxtStatus read_frame(std::span<std::uint16_t> codes);
  /// 1-based line of the last error (or of the last value read).
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  [[nodiscard]] std::size_t frames_read() const noexcept { return frames_; }

 private:
  /// The next line without its '\n' (as std::getline: a last line without one
  /// counts); false at the end of the input. Valid until the next call.
  bool next_line(std::string_view& line);

  std::istream& in_;
  std::string buf_;      ///< read ahead in blocks (std::getline per value was most of replay's time)
  std::size_t pos_ = 0;  ///< first unread byte of buf_
  bool eof_ = false;
  std::size_t line_ = 0;
  std::size_t frames_ = 0;
};

}  // namespace radavoid::sim
