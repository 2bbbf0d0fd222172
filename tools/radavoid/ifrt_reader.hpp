#pragma once
/// @file
/// Reader of the Infineon Radar GUI / ComLib text recording (`IFRT`,
/// docs/interfaces.md): a first line `IFRT`; comment lines starting with
/// `##`; the header, one `# Key = value` line per field (ifx_recording.hpp);
/// then per frame a line `# Frame_Number = N` followed by one value per line,
/// chirps x samples x RX x 2 of them in the header's layout.
///
/// A frame with a line that is not a number, a value outside the ADC's
/// range, too few values (the next frame's line comes early, or the file
/// ends) or too many is dropped and counted with its reason (drops()); the
/// reader goes on at the next `# Frame_Number` line.
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "ifx_recording.hpp"

namespace radavoid::tools {

class IfrtReader final : public IfxRecordingReader {
 public:
  explicit IfrtReader(std::istream& in) : IfxRecordingReader(in) {}
  bool read_header(std::string& error) override;
  /// A dropped frame's detail() starts with its line number.
  IfxReadStatus read_frame(std::vector<std::uint16_t>& codes, std::uint32_t& frame_number) override;

 private:
  bool next_line();
  IfxReadStatus drop(const std::string& reason, std::size_t line) {
    return IfxRecordingReader::drop(reason, "line " + std::to_string(line));
  }

  std::string line_;
  bool have_line_ = false;  ///< line_ holds a line not yet used (a frame marker read ahead)
  std::size_t line_no_ = 0;
};

/// `# Frame_Number = N` (N a whole number of at most 10 digits): true with N.
[[nodiscard]] bool parse_ifrt_frame_marker(const std::string& line, std::uint32_t& number);

}  // namespace radavoid::tools
