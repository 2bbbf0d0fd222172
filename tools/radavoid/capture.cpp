#include "capture.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "cli.hpp"
#include "firmware/log/log_records.hpp"
#include "link_stream.hpp"
#include "run_writer.hpp"
#include "serial_tty.hpp"

namespace radavoid::tools {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

const std::vector<OptionSpec> kOptions = {
    {"port", true, "DEV", "serial device of the log stream (a tty, or a pty)"},
    {"baud", true, "B", "baud rate (default 115200)"},
    {"out", true, "DIR", "output directory for the CSV files (created if missing)"},
    {"duration-s", true, "S", "stop after S seconds (default: until the port closes or Ctrl-C)"},
    {"frames-out", true, "FILE",
     "write the raw frames of the board's recording mode to FILE (the stock firmware's frame messages: "
     "`radavoid replay --format ifx-frames` reads it)"},
};

struct Counts {
  std::uint64_t detections = 0, tracks = 0, commands = 0, health = 0, events = 0, replies = 0;
};

void print_summary(const fw::log::DecoderStats& s, const Counts& c, std::FILE* to) {
  std::fprintf(to,
               "capture: %u records (%llu detections, %llu tracks, %llu commands, %llu health, %llu events); "
               "bad frames: %u crc, %u cobs, %u overlong, %u malformed, %u unknown; %u records lost (sequence gaps)\n",
               s.records, static_cast<unsigned long long>(c.detections), static_cast<unsigned long long>(c.tracks),
               static_cast<unsigned long long>(c.commands), static_cast<unsigned long long>(c.health),
               static_cast<unsigned long long>(c.events), s.crc_errors, s.cobs_errors, s.overlong_frames, s.malformed,
               s.unknown, s.sequence_gaps);
}

void print_raw_summary(const RawFrameStats& r, std::FILE* to) {
  std::fprintf(to, "capture: %llu raw frames; %llu bad, %llu overlong; %llu raw frames lost (sequence gaps)\n",
               static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.bad),
               static_cast<unsigned long long>(r.overlong), static_cast<unsigned long long>(r.sequence_gaps));
}

}  // namespace

int capture_main(int argc, const char* const argv[]) {
  const std::string synopsis = "radavoid capture --port DEV [--baud B] --out DIR [--duration-s S] [--frames-out FILE]";
  Args args;
  if (!args.parse(argc, argv, 2, kOptions)) {
    std::fprintf(stderr, "radavoid capture: %s\n", args.error().c_str());
    return 2;
  }
  if (args.has("help")) {
    std::fputs(usage_text(synopsis,
                          "Decodes the board's log stream (COBS frames with CRC-16) into detections.csv, "
                          "tracks.csv, commands.csv, health.csv and events.csv, and the raw frames of the "
                          "recording mode (`record on`) into --frames-out. Frames with a bad CRC or "
                          "layout are counted and skipped; the rest are kept.",
                          kOptions)
                   .c_str(),
               stdout);
    return 0;
  }
  unsigned long long baud = 115200;
  double duration_s = 0.0;
  if (!args.get_u64("baud", 300, 4'000'000, baud) || !args.get_double("duration-s", 0.0, 1e7, duration_s)) {
    std::fprintf(stderr, "radavoid capture: %s\n", args.error().c_str());
    return 2;
  }
  if (!args.positional().empty()) {
    std::fprintf(stderr, "radavoid capture: unexpected argument '%s'\n", args.positional()[0].c_str());
    return 2;
  }
  const auto port = args.get("port");
  const auto out = args.get("out");
  if (!port || !out) {
    std::fprintf(stderr, "radavoid capture: --port and --out are required (see --help)\n");
    return 2;
  }
  std::string error;
  const int fd = open_serial(*port, static_cast<unsigned long>(baud), error);
  if (fd < 0) {
    std::fprintf(stderr, "radavoid capture: %s\n", error.c_str());
    return 2;
  }
  RunWriter writer;
  if (!writer.open(*out, error)) {
    std::fprintf(stderr, "radavoid capture: %s\n", error.c_str());
    ::close(fd);
    return 2;
  }
  std::ofstream frames_out;
  const auto frames_path = args.get("frames-out");
  if (frames_path) {
    frames_out.open(*frames_path, std::ios::binary | std::ios::trunc);
    if (!frames_out) {
      std::fprintf(stderr, "radavoid capture: cannot write %s\n", frames_path->c_str());
      ::close(fd);
      return 2;
    }
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool progress = ::isatty(STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  Counts counts;
  LinkStreamReader reader(
      [&](const fw::log::DecodedRecord& r) {
        switch (r.header.type) {
          case fw::log::RecordType::kDetections:
            writer.detections(r.detections);
            ++counts.detections;
            break;
          case fw::log::RecordType::kTracks:
            writer.tracks(r.header.frame, r.tracks);
            ++counts.tracks;
            break;
          case fw::log::RecordType::kCommand:
            writer.command(r.header.frame, r.command);
            ++counts.commands;
            break;
          case fw::log::RecordType::kHealth:
            writer.health(r.header, r.health);
            ++counts.health;
            break;
          case fw::log::RecordType::kEvent:
            writer.event(r.header, r.event);
            ++counts.events;
            break;
          case fw::log::RecordType::kReply:  // answers to `radavoid config --port` (another client)
            ++counts.replies;
            break;
          case fw::log::RecordType::kRawFrame:  // handed to the raw-frame handler instead
            break;
        }
      },
      [&](const fw::log::RecordHeader&, std::span<const std::uint8_t> message) {
        if (frames_out.is_open()) {
          frames_out.write(reinterpret_cast<const char*>(message.data()), static_cast<std::streamsize>(message.size()));
        }
      });
  std::uint8_t chunk[512];
  int status = 0;
  while (g_stop == 0) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EIO) {  // EIO: the other end hung up (unplugged, pty closed)
        std::fprintf(stderr, "radavoid capture: %s: %s\n", port->c_str(), std::strerror(errno));
        status = 2;
      }
      break;
    }
    reader.feed(std::span<const std::uint8_t>(chunk, static_cast<std::size_t>(n)));
    const auto now = std::chrono::steady_clock::now();
    if (duration_s > 0.0 && std::chrono::duration<double>(now - start).count() >= duration_s) break;
    if (progress && now - last_progress >= std::chrono::seconds(1)) {
      last_progress = now;
      std::fprintf(stderr, "\r");
      print_summary(reader.log_stats(), counts, stderr);
    }
  }
  ::close(fd);
  if (!writer.close(error)) {
    std::fprintf(stderr, "radavoid capture: %s\n", error.c_str());
    status = 2;
  }
  if (frames_out.is_open()) {
    frames_out.close();
    if (!frames_out) {
      std::fprintf(stderr, "radavoid capture: writing %s failed\n", frames_path->c_str());
      status = 2;
    }
  }
  print_summary(reader.log_stats(), counts, stdout);
  if (frames_path || reader.raw_stats().frames != 0) print_raw_summary(reader.raw_stats(), stdout);
  return status;
}

}  // namespace radavoid::tools
