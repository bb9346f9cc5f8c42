#pragma once
// Line-oriented parsing of the recording's CSV indexes, with file:line in every error.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sov/common/result.h"
#include "sov/common/time.h"

namespace sov::recording::detail {

/// One data row of a CSV file: its 1-based line number and its comma-separated fields (trimmed).
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;
};

/// Reads FILE: lines starting with '#' are comments (the header), blank lines are skipped, CR LF is
/// accepted. Every data row must have `columns` fields.
Result<std::vector<CsvRow>> read_csv(const std::filesystem::path& file, std::size_t columns);

/// "file:line: message", the GNU form editors and people both read.
std::string at(const std::filesystem::path& file, int line, std::string_view message);

Result<TimestampNs> parse_timestamp(const std::string& field, const std::filesystem::path& file, int line);
Result<double> parse_double(const std::string& field, const std::filesystem::path& file, int line);

/// Checks that each timestamp is larger than the one before (reports unsorted or duplicate rows).
Status check_increasing(TimestampNs previous, TimestampNs t, const std::filesystem::path& file, int line);

}  // namespace sov::recording::detail
