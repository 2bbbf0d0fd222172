#include "config_command.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>

#include "board_command.hpp"
#include "cli.hpp"
#include "config_file.hpp"
#include "firmware/config/config.hpp"

namespace radavoid::tools {
namespace {

const std::vector<OptionSpec> kOptions = {
    {"keys", false, "", "list every key with its default, allowed values and meaning"},
    {"check", true, "FILE", "check a configuration file: print the errors, or the resulting configuration"},
    {"defaults", false, "", "print the default configuration as a key = value file"},
};

std::string allowed(const fw::config::KeyInfo& k) {
  std::ostringstream s;
  switch (k.type) {
    case fw::config::KeyType::kBool: return "true | false";
    case fw::config::KeyType::kChannelOrder: return "permutation of AETR";
    case fw::config::KeyType::kEnum:
      for (std::size_t i = 0; i < k.names.size(); ++i) s << (i ? " | " : "") << k.names[i];
      return s.str();
    case fw::config::KeyType::kF32:
      s << (k.min_exclusive ? "(" : "[") << k.min_f32 << ", " << k.max_f32 << (k.max_exclusive ? ")" : "]");
      return s.str();
    default:
      s << k.min_int << ".." << k.max_int << (k.power_of_two ? ", power of two" : "");
      return s.str();
  }
}

}  // namespace

int config_main(int argc, const char* const argv[]) {
  // With --port: a command to the board over its host link.
  for (int i = 2; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--port") return board_command_main(argc, argv);
  }
  Args args;
  if (!args.parse(argc, argv, 2, kOptions) || !args.positional().empty()) {
    std::fprintf(stderr, "radavoid config: %s\n",
                 args.error().empty() ? ("unexpected argument '" + args.positional()[0] + "'").c_str()
                                      : args.error().c_str());
    return 2;
  }
  if (args.has("help") || (!args.has("keys") && !args.has("check") && !args.has("defaults"))) {
    std::fputs(usage_text("radavoid config (--keys | --defaults | --check FILE)",
                          "The configuration keys of the firmware (the same parser and rules as the board's "
                          "serial configuration command and `--config` of replay and sim).",
                          kOptions)
                   .c_str(),
               args.has("help") ? stdout : stderr);
    return args.has("help") ? 0 : 2;
  }
  const auto defaults = std::make_unique<fw::config::FirmwareConfig>();
  if (args.has("keys")) {
    std::array<char, 64> buf{};
    std::printf("%-34s %-16s %-44s %s\n", "key", "default", "allowed", "meaning");
    for (const auto& k : fw::config::keys()) {
      TextWriter w(buf);
      (void)fw::config::write_config_value(*defaults, k.name, w);
      std::printf("%-34.*s %-16.*s %-44s %.*s\n", static_cast<int>(k.name.size()), k.name.data(),
                  static_cast<int>(w.size()), buf.data(), allowed(k).c_str(), static_cast<int>(k.meaning.size()),
                  k.meaning.data());
    }
    return 0;
  }
  if (args.has("defaults")) {
    std::array<char, kMaxConfigTextBytes> text{};
    TextWriter w(text);
    fw::config::write_config_text(*defaults, w);
    std::fwrite(text.data(), 1, w.size(), stdout);
    return 0;
  }
  const std::string path = *args.get("check");
  std::string content;
  std::string error;
  if (!read_text_file(path, content, error)) {
    std::fprintf(stderr, "radavoid config: %s\n", error.c_str());
    return 2;
  }
  auto config = std::make_unique<fw::config::FirmwareConfig>();
  fw::config::ConfigReport report;
  if (fw::config::load_config_text(content, *config, report) != fw::config::ConfigStatus::kOk) {
    std::array<char, 256> line{};
    for (std::size_t i = 0; i < report.count; ++i) {
      TextWriter w(line);
      fw::config::describe_error(report.errors[i], w);
      std::fprintf(stderr, "%s: %s\n", path.c_str(), line.data());
    }
    if (report.errors_total > report.count) {
      std::fprintf(stderr, "%s: ... and %u more errors\n", path.c_str(),
                   static_cast<unsigned>(report.errors_total - report.count));
    }
    return 2;
  }
  std::array<char, kMaxConfigTextBytes> text{};
  TextWriter w(text);
  fw::config::write_config_text(*config, w);
  std::fwrite(text.data(), 1, w.size(), stdout);
  return 0;
}

}  // namespace radavoid::tools
