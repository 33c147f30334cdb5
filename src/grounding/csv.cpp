#include "ris/grounding/csv.h"

#include <charconv>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::grounding {

std::vector<CsvRecord> parse_csv(std::string_view text) {
  std::vector<CsvRecord> records;
  std::size_t i = 0;
  std::size_t line = 1;
  const std::size_t n = text.size();
  while (i < n) {
    CsvRecord record{line, {}};
    for (;;) {
      std::string field;
      const std::size_t column = record.fields.size() + 1;
      if (i < n && text[i] == '"') {
        const std::size_t opened = line;
        ++i;
        for (;;) {
          if (i >= n) {
            throw InputError(fmt::format("CSV line {}: the quoted field {} opened on this line is never closed",
                                         opened, column));
          }
          const char c = text[i];
          if (c == '"') {
            if (i + 1 < n && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (c == '\n') ++line;
          field += c;
          ++i;
        }
        const bool at_end = i >= n || text[i] == ',' || text[i] == '\n' ||
                            (text[i] == '\r' && (i + 1 >= n || text[i + 1] == '\n'));
        if (!at_end) {
          throw InputError(fmt::format("CSV line {}: unexpected character '{}' after the closing quote of field {}",
                                       line, text[i], column));
        }
      } else {
        while (i < n && text[i] != ',' && text[i] != '\n') {
          if (text[i] == '\r' && (i + 1 >= n || text[i + 1] == '\n')) break;
          if (text[i] == '"') {
            throw InputError(fmt::format("CSV line {}: a quote inside the unquoted field {}; quote the whole field "
                                         "and double the quote (\"\")",
                                         line, column));
          }
          field += text[i++];
        }
      }
      record.fields.push_back(std::move(field));
      if (i < n && text[i] == ',') {
        ++i;
        continue;
      }
      if (i < n && text[i] == '\r') ++i;
      if (i < n && text[i] == '\n') {
        ++i;
        ++line;
      }
      break;
    }
    const bool blank = record.fields.size() == 1 && record.fields[0].empty();
    if (!blank) records.push_back(std::move(record));
  }
  return records;
}

std::string_view trim_csv_field(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

double parse_csv_double(std::string_view field, std::size_t line, const std::string& what) {
  std::string_view s = trim_csv_field(field);
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec == std::errc::result_out_of_range) {
    throw InputError(fmt::format("CSV line {}: {} is '{}', which is out of the range of a double", line, what, field));
  }
  if (ec != std::errc() || end != s.data() + s.size()) {
    throw InputError(fmt::format("CSV line {}: {} is '{}', expected a number", line, what, field));
  }
  if (!std::isfinite(x)) {
    throw InputError(fmt::format("CSV line {}: {} is '{}', expected a finite number", line, what, field));
  }
  return x;
}

}  // namespace ris::grounding
