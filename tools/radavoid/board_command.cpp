#include "board_command.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "cli.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "link_stream.hpp"
#include "serial_tty.hpp"

namespace radavoid::tools {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"port", true, "DEV", "the board's host-link port (its USB CDC device, e.g. /dev/ttyACM0)"},
    {"baud", true, "B", "baud rate (default 115200; a USB CDC port ignores it)"},
    {"timeout-s", true, "S", "how long to wait for the reply (default 5: a set waits for the RC stream to stop)"},
};

const char* status_name(std::uint8_t s) {
  switch (static_cast<fw::hostlink::CommandStatus>(s)) {
    case fw::hostlink::CommandStatus::kOk:
      return "ok";
    case fw::hostlink::CommandStatus::kUnknownCommand:
      return "unknown command";
    case fw::hostlink::CommandStatus::kBadArguments:
      return "bad arguments";
    case fw::hostlink::CommandStatus::kRejected:
      return "rejected";
    case fw::hostlink::CommandStatus::kFlashError:
      return "flash error";
    case fw::hostlink::CommandStatus::kNoStore:
      return "no store";
    case fw::hostlink::CommandStatus::kApplyFailed:
      return "not applied";
  }
  return "unknown status";
}

}  // namespace

int board_command_main(int argc, const char* const argv[]) {
  const std::string synopsis =
      "radavoid config --port DEV [--timeout-s S] (get KEY | set KEY = VALUE | defaults | save | health | "
      "record on|off)";
  Args args;
  if (!args.parse(argc, argv, 2, kOptions)) {
    std::fprintf(stderr, "radavoid config: %s\n", args.error().c_str());
    return 2;
  }
  if (args.has("help") || args.positional().empty()) {
    std::fputs(usage_text(synopsis,
                          "Sends one command to the board over its host-link port and prints the reply. "
                          "The log stream on the same port is read past, not kept (use capture for that).",
                          kOptions)
                   .c_str(),
               args.has("help") ? stdout : stderr);
    return args.has("help") ? 0 : 2;
  }
  unsigned long long baud = 115200;
  double timeout_s = 5.0;
  if (!args.get_u64("baud", 300, 4'000'000, baud) || !args.get_double("timeout-s", 0.1, 600.0, timeout_s)) {
    std::fprintf(stderr, "radavoid config: %s\n", args.error().c_str());
    return 2;
  }
  std::string text;
  for (const auto& word : args.positional()) text += (text.empty() ? "" : " ") + word;
  std::uint8_t frame[fw::hostlink::kMaxCommandFrameBytes];
  const auto id = static_cast<std::uint16_t>(std::random_device{}() & 0xFFFFU);
  const std::size_t n = fw::hostlink::encode_command(id, text, frame);
  if (n == 0) {
    std::fprintf(stderr, "radavoid config: the command is longer than %zu characters\n", kMaxHostCommandChars);
    return 2;
  }
  std::string error;
  const int fd = open_serial(*args.get("port"), static_cast<unsigned long>(baud), error, true);
  if (fd < 0) {
    std::fprintf(stderr, "radavoid config: %s\n", error.c_str());
    return 2;
  }
  // A leading delimiter ends whatever partial frame the board may hold.
  const std::uint8_t zero = 0x00;
  if (::write(fd, &zero, 1) != 1 || ::write(fd, frame, n) != static_cast<ssize_t>(n)) {
    std::fprintf(stderr, "radavoid config: writing to %s: %s\n", args.get("port")->c_str(), std::strerror(errno));
    ::close(fd);
    return 2;
  }
  bool answered = false;
  int status = 2;
  LinkStreamReader reader(
      [&](const fw::log::DecodedRecord& r) {
        if (answered || r.header.type != fw::log::RecordType::kReply || r.reply.request_id != id) return;
        answered = true;
        const std::string reply(r.reply.text.data(), r.reply.length);
        if (r.reply.status == 0) {
          std::printf("%s\n", reply.c_str());
          status = 0;
        } else {
          std::fprintf(stderr, "radavoid config: board: %s: %s\n", status_name(r.reply.status), reply.c_str());
          status = 1;
        }
      },
      nullptr);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::uint8_t chunk[4096];
  while (!answered && std::chrono::steady_clock::now() < deadline) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR) continue;
      std::fprintf(stderr, "radavoid config: %s: %s\n", args.get("port")->c_str(), std::strerror(errno));
      break;
    }
    reader.feed(std::span<const std::uint8_t>(chunk, static_cast<std::size_t>(got)));
  }
  ::close(fd);
  if (!answered) std::fprintf(stderr, "radavoid config: no reply from the board within %.1f s\n", timeout_s);
  return status;
}

}  // namespace radavoid::tools
