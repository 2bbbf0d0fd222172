// The host link's command decoder (what the board reads from its USB port)
// on arbitrary bytes: no crash, bounded text, and every accepted command
// re-encodes to a frame that decodes to the same id and text.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/hostlink/host_command.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radavoid::fw::hostlink;
  CommandDecoder decoder;
  std::uint32_t accepted = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (!decoder.push(data[i])) continue;
    ++accepted;
    const std::string text(decoder.text());
    const std::uint16_t id = decoder.request_id();
    FUZZ_CHECK(text.size() <= radavoid::kMaxHostCommandChars);
    const CommandWords w = split_command(text);
    FUZZ_CHECK(w.verb.size() + w.rest.size() <= text.size());
    std::array<std::uint8_t, kMaxCommandFrameBytes> frame{};
    const std::size_t n = encode_command(id, text, frame);
    FUZZ_CHECK(n > 0 && n <= frame.size());
    CommandDecoder again;
    bool done = false;
    for (std::size_t k = 0; k < n; ++k) done = again.push(frame[k]) || done;
    FUZZ_CHECK(done && again.request_id() == id && again.text() == text);
  }
  FUZZ_CHECK(decoder.stats().commands == accepted);
  return 0;
}
