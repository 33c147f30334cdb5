// CSV as the knowledge exchange and the scene files read it (RFC 4180).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ris::grounding {

struct CsvRecord {
  std::size_t line;  ///< 1-based line on which the record starts.
  std::vector<std::string> fields;
};

/// Splits RFC 4180 text into records: comma-separated fields, records ended by LF or CRLF, fields optionally
/// quoted (a quoted field may hold commas, newlines and "" for a quote). Blank lines are skipped. Throws
/// InputError naming the line of an unclosed quote or a stray one.
std::vector<CsvRecord> parse_csv(std::string_view text);

/// The field without leading and trailing blanks and tabs.
std::string_view trim_csv_field(std::string_view s);

/// A whole field as a finite double (a leading + allowed); throws InputError "CSV line <line>: <what> is '<field>',
/// expected a number" (or a finite number, or one in range).
double parse_csv_double(std::string_view field, std::size_t line, const std::string& what);

}  // namespace ris::grounding
