#pragma once
// \brief A small command-line parser shared by the project's programs: `--flag VALUE`,
// `--flag=VALUE`, switches and positional arguments, with generated --help text and errors that
// name the flag. Usage errors exit with code 2 (kUsageExit) by convention.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sov/common/result.h"

namespace sov::cli {

constexpr int kUsageExit = 2;

class Parser {
 public:
  Parser(std::string program, std::string synopsis, std::string description);

  /// A flag with a value; `value_name` appears in the help text.
  void add_option(std::string name, std::string value_name, std::string help);
  /// A flag without a value.
  void add_switch(std::string name, std::string help);
  /// Names the positional arguments (help text only); `count` of them are required.
  void set_positionals(std::string names, std::size_t required, std::size_t max);

  /// Parses argv[first..argc). "--help" sets help_requested().
  Status parse(int argc, const char* const* argv, int first = 1);

  /// parse(), then the usual handling: on --help prints help() to stdout and returns 0; on a usage
  /// error prints it to stderr and returns kUsageExit; returns nullopt when the program goes on.
  std::optional<int> parse_or_exit_code(int argc, const char* const* argv, int first = 1);

  bool help_requested() const { return help_; }
  std::string help() const;

  bool has(std::string_view name) const;
  std::optional<std::string> value(std::string_view name) const;
  /// The flag's value as an integer in [lo, hi]; an error names the flag when it is not one.
  Result<std::optional<std::int64_t>> int_value(std::string_view name, std::int64_t lo,
                                                std::int64_t hi) const;
  /// The flag's value as a finite decimal number in [lo, hi]; an error names the flag otherwise.
  Result<std::optional<double>> double_value(std::string_view name, double lo, double hi) const;
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  struct Flag {
    std::string name, value_name, help;
    bool takes_value = false;
    std::optional<std::string> value;
    bool seen = false;
  };
  const Flag* find(std::string_view name) const;
  Flag* find(std::string_view name);

  std::string program_, synopsis_, description_, positional_names_;
  std::size_t positional_required_ = 0, positional_max_ = 0;
  std::vector<Flag> flags_;
  std::vector<std::string> positionals_;
  bool help_ = false;
};

/// Parses a whole decimal integer; nullopt on anything else.
std::optional<std::int64_t> parse_int64(std::string_view text);
/// Parses a whole finite decimal number (no inf, no nan); nullopt on anything else.
std::optional<double> parse_double(std::string_view text);

}  // namespace sov::cli
