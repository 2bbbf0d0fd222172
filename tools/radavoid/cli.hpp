#pragma once
/// @file
/// Command-line parsing for the radavoid subcommands: `--name value`,
/// `--name=value` and `--flag`; every option must be declared, unknown ones
/// are an error (exit code 2 with one clear line).

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace radavoid::tools {

struct OptionSpec {
  std::string name;  ///< without the leading "--"
  bool takes_value = true;
  std::string value_name;  ///< for --help, e.g. "DEV"
  std::string help;
};

class Args {
 public:
  /// Parses argv[first..argc). Returns false with `error()` set on a problem.
  bool parse(int argc, const char* const argv[], int first, const std::vector<OptionSpec>& specs);
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] bool has(const std::string& name) const { return values_.count(name) != 0; }
  [[nodiscard]] std::optional<std::string> get(const std::string& name) const;
  [[nodiscard]] const std::vector<std::string>& positional() const { return positional_; }

  /// Typed access with range checks; false with `error()` set when invalid.
  bool get_u64(const std::string& name, unsigned long long lo, unsigned long long hi, unsigned long long& out);
  bool get_double(const std::string& name, double lo, double hi, double& out);

 private:
  std::map<std::string, std::string> values_;
  std::vector<std::string> positional_;
  std::string error_;
};

/// "Usage: ..." text with one line per option.
std::string usage_text(const std::string& synopsis, const std::string& description,
                       const std::vector<OptionSpec>& specs);

}  // namespace radavoid::tools
