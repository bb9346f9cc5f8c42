#include "text_table.h"

#include <charconv>
#include <cmath>
#include <fstream>

namespace sov::recording::detail {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

}  // namespace

std::string at(const std::filesystem::path& file, int line, std::string_view message) {
  return file.string() + ":" + std::to_string(line) + ": " + std::string(message);
}

Result<std::vector<CsvRow>> read_csv(const std::filesystem::path& file, std::size_t columns) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": missing or unreadable");
  std::vector<CsvRow> rows;
  std::string line;
  int number = 0;
  constexpr std::size_t kMaxLine = 4096;  // a peer-controlled input gets a limit
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > kMaxLine)
      return make_error(ErrorCode::kInvalidInput, at(file, number, "line too long"));
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    CsvRow row{number, {}};
    std::size_t start = 0;
    while (true) {
      const auto comma = t.find(',', start);
      row.fields.push_back(trim(
          std::string_view(t).substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (row.fields.size() != columns) {
      return make_error(ErrorCode::kInvalidInput,
                        at(file, number,
                           "malformed row: expected " + std::to_string(columns) +
                               " comma-separated fields, got " + std::to_string(row.fields.size())));
    }
    rows.push_back(std::move(row));
  }
  if (in.bad()) return make_error(ErrorCode::kIo, file.string() + ": read error");
  return rows;
}

Result<TimestampNs> parse_timestamp(const std::string& field, const std::filesystem::path& file, int line) {
  TimestampNs t = 0;
  const auto* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, t);
  if (ec != std::errc() || ptr != end || field.empty() || t < 0) {
    return make_error(
        ErrorCode::kInvalidInput,
        at(file, line, "malformed row: timestamp '" + field + "' is not a non-negative integer (ns)"));
  }
  return t;
}

Result<double> parse_double(const std::string& field, const std::filesystem::path& file, int line) {
  double v = 0;
  const auto* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, v);
  if (ec != std::errc() || ptr != end || field.empty() || !std::isfinite(v)) {
    return make_error(ErrorCode::kInvalidInput,
                      at(file, line, "malformed row: '" + field + "' is not a finite number"));
  }
  return v;
}

Status check_increasing(TimestampNs previous, TimestampNs t, const std::filesystem::path& file, int line) {
  if (t == previous) {
    return make_error(ErrorCode::kInvalidInput, at(file, line, "duplicate timestamp " + std::to_string(t)));
  }
  if (t < previous) {
    return make_error(
        ErrorCode::kInvalidInput,
        at(file, line, "unsorted timestamps: " + std::to_string(t) + " after " + std::to_string(previous)));
  }
  return {};
}

}  // namespace sov::recording::detail
