#include "sov/common/cli.h"

#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

namespace sov::cli {

std::optional<std::int64_t> parse_int64(std::string_view text) {
  std::int64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

std::optional<double> parse_double(std::string_view text) {
  double v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

Parser::Parser(std::string program, std::string synopsis, std::string description)
    : program_(std::move(program)), synopsis_(std::move(synopsis)), description_(std::move(description)) {}

void Parser::add_option(std::string name, std::string value_name, std::string help) {
  flags_.push_back({std::move(name), std::move(value_name), std::move(help), true, std::nullopt, false});
}

void Parser::add_switch(std::string name, std::string help) {
  flags_.push_back({std::move(name), "", std::move(help), false, std::nullopt, false});
}

void Parser::set_positionals(std::string names, std::size_t required, std::size_t max) {
  positional_names_ = std::move(names);
  positional_required_ = required;
  positional_max_ = max;
}

const Parser::Flag* Parser::find(std::string_view name) const {
  for (const Flag& f : flags_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

Parser::Flag* Parser::find(std::string_view name) {
  return const_cast<Flag*>(static_cast<const Parser*>(this)->find(name));
}

Status Parser::parse(int argc, const char* const* argv, int first) {
  auto usage = [&](const std::string& what) {
    return make_error(ErrorCode::kInvalidInput, program_ + ": " + what + " (see " + program_ + " --help)");
  };
  for (int i = first; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      continue;
    }
    if (arg.size() > 2 && arg.substr(0, 2) == "--") {
      std::string_view name = arg;
      std::optional<std::string> inline_value;
      if (const auto eq = arg.find('='); eq != std::string_view::npos) {
        name = arg.substr(0, eq);
        inline_value = std::string(arg.substr(eq + 1));
      }
      Flag* flag = find(name);
      if (!flag) return usage("unknown option " + std::string(name));
      if (flag->seen) return usage(std::string(name) + " given twice");
      flag->seen = true;
      if (!flag->takes_value) {
        if (inline_value) return usage(std::string(name) + " takes no value");
        continue;
      }
      if (inline_value) {
        flag->value = *inline_value;
      } else {
        if (i + 1 >= argc) return usage(std::string(name) + " needs a value (" + flag->value_name + ")");
        flag->value = argv[++i];
      }
      continue;
    }
    positionals_.emplace_back(arg);
  }
  if (help_) return {};
  if (positionals_.size() < positional_required_) return usage("missing " + positional_names_);
  if (positionals_.size() > positional_max_)
    return usage("unexpected argument '" + positionals_.back() + "'");
  return {};
}

std::optional<int> Parser::parse_or_exit_code(int argc, const char* const* argv, int first) {
  if (auto s = parse(argc, argv, first); !s) {
    std::cerr << s.error().message << "\n";
    return kUsageExit;
  }
  if (help_) {
    std::cout << help();
    return 0;
  }
  return std::nullopt;
}

std::string Parser::help() const {
  std::ostringstream os;
  os << "Usage: " << program_ << " " << synopsis_ << "\n\n" << description_ << "\n\nOptions:\n";
  for (const Flag& f : flags_) {
    std::string left = "  " + f.name + (f.takes_value ? " " + f.value_name : "");
    os << left;
    if (left.size() < 28)
      os << std::string(28 - left.size(), ' ');
    else
      os << "\n" << std::string(28, ' ');
    os << f.help << "\n";
  }
  os << "  --help                    this text\n";
  return os.str();
}

bool Parser::has(std::string_view name) const {
  const Flag* f = find(name);
  return f && f->seen;
}

std::optional<std::string> Parser::value(std::string_view name) const {
  const Flag* f = find(name);
  return f ? f->value : std::nullopt;
}

Result<std::optional<std::int64_t>> Parser::int_value(std::string_view name, std::int64_t lo,
                                                      std::int64_t hi) const {
  auto v = value(name);
  if (!v) return std::optional<std::int64_t>();
  auto n = parse_int64(*v);
  if (!n || *n < lo || *n > hi) {
    return make_error(ErrorCode::kInvalidInput, program_ + ": " + std::string(name) +
                                                    " must be an integer in " + std::to_string(lo) + ".." +
                                                    std::to_string(hi) + ", got '" + *v + "'");
  }
  return std::optional<std::int64_t>(*n);
}

Result<std::optional<double>> Parser::double_value(std::string_view name, double lo, double hi) const {
  auto v = value(name);
  if (!v) return std::optional<double>();
  auto x = parse_double(*v);
  if (!x || *x < lo || *x > hi) {
    std::ostringstream range;
    range << lo << ".." << hi;
    return make_error(
        ErrorCode::kInvalidInput,
        program_ + ": " + std::string(name) + " must be a number in " + range.str() + ", got '" + *v + "'");
  }
  return std::optional<double>(*x);
}

}  // namespace sov::cli
