#include "session.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

namespace radavoid::tools {
namespace {

constexpr const char* kHeader = "t_us,event,data";

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool parse_u64(const std::string& s, std::uint64_t& out) {
  if (s.empty() || s.size() > 19) return false;
  out = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    out = out * 10U + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

}  // namespace

SessionWriter::~SessionWriter() {
  if (f_ != nullptr) std::fclose(f_);
}

bool SessionWriter::open(const std::string& path, std::string& error) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  path_ = path;
  std::fprintf(f_, "%s\n", kHeader);
  return true;
}

void SessionWriter::fc_bytes(std::uint64_t t_us, const std::vector<std::uint8_t>& bytes) {
  if (f_ == nullptr || bytes.empty()) return;
  std::fprintf(f_, "%llu,fc,", static_cast<unsigned long long>(t_us));
  for (const std::uint8_t b : bytes) std::fprintf(f_, "%02x", static_cast<unsigned>(b));
  std::fputc('\n', f_);
}

void SessionWriter::frame(std::uint64_t t_us) {
  if (f_ != nullptr) std::fprintf(f_, "%llu,frame,\n", static_cast<unsigned long long>(t_us));
}

bool SessionWriter::finish(std::uint64_t t_us, std::string& error) {
  if (f_ == nullptr) return true;
  std::fprintf(f_, "%llu,end,\n", static_cast<unsigned long long>(t_us));
  const bool ok = std::ferror(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) {
    error = path_ + ": write failed";
    return false;
  }
  return true;
}

bool read_session(const std::string& path, std::vector<SessionEvent>& events, std::string& error) {
  events.clear();
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read";
    return false;
  }
  std::string line;
  std::size_t n = 1;
  const auto fail = [&](const std::string& why) {
    error = path + ": line " + std::to_string(n) + ": " + why;
    return false;
  };
  if (!std::getline(in, line) || line != kHeader) return fail(std::string("expected the header '") + kHeader + "'");
  bool ended = false;
  std::uint64_t last_t = 0;
  while (std::getline(in, line)) {
    ++n;
    if (ended) return fail("text after the end line");
    const auto c1 = line.find(',');
    const auto c2 = c1 == std::string::npos ? std::string::npos : line.find(',', c1 + 1);
    if (c2 == std::string::npos) return fail("expected t_us,event,data");
    SessionEvent e;
    if (!parse_u64(line.substr(0, c1), e.t_us)) return fail("t_us is not a whole number of microseconds");
    if (e.t_us < last_t) return fail("time goes back");
    last_t = e.t_us;
    const std::string kind = line.substr(c1 + 1, c2 - c1 - 1);
    const std::string data = line.substr(c2 + 1);
    if (kind == "fc") {
      e.kind = SessionEvent::Kind::kFc;
      if (data.empty() || data.size() % 2 != 0) return fail("fc data must be an even number of hex digits");
      for (std::size_t i = 0; i < data.size(); i += 2) {
        const int hi = hex_digit(data[i]);
        const int lo = hex_digit(data[i + 1]);
        if (hi < 0 || lo < 0) return fail("fc data is not hex");
        e.bytes.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
      }
    } else if (kind == "frame" || kind == "end") {
      if (!data.empty()) return fail(kind + " takes no data");
      e.kind = kind == "frame" ? SessionEvent::Kind::kFrame : SessionEvent::Kind::kEnd;
      ended = kind == "end";
    } else {
      return fail("unknown event '" + kind + "' (fc, frame, end)");
    }
    events.push_back(std::move(e));
  }
  if (!ended) return fail("no end line (the file is truncated)");
  return true;
}

void SessionFcSide::advance_to(std::uint64_t now_us) {
  for (; next_ < events_.size() && events_[next_].t_us <= now_us; ++next_) {
    if (events_[next_].kind == SessionEvent::Kind::kFc) port_.inject_rx(events_[next_].bytes);
  }
  (void)port_.take_tx();
}

}  // namespace radavoid::tools
