#include "nav/core/csv.h"

#include <charconv>
#include <cmath>

#include "nav/core/errors.h"

namespace semnav {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

void CsvRow::Fail(std::size_t column, const std::string& why) const {
  throw InputError(std::string(source_) + ":" + std::to_string(line_) + ": column " +
                   std::to_string(column + 1) + ": " + why);
}

void CsvRow::Fail(const std::string& why) const {
  throw InputError(std::string(source_) + ":" + std::to_string(line_) + ": " + why);
}

void CsvRow::ExpectSize(std::size_t n) const {
  if (fields_.size() != n) {
    Fail("expected " + std::to_string(n) + " fields, got " + std::to_string(fields_.size()));
  }
}

std::string_view CsvRow::Text(std::size_t column) const {
  if (column >= fields_.size()) Fail(column, "missing field");
  return fields_[column];
}

double CsvRow::Double(std::size_t column) const {
  const std::string_view s = Text(column);
  double value = 0.0;
  const char* begin = s.data();
  if (!s.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    Fail(column, "expected a number, got '" + std::string(s) + "'");
  }
  if (!std::isfinite(value)) Fail(column, "value '" + std::string(s) + "' is not finite");
  return value;
}

std::int64_t CsvRow::Int(std::size_t column) const {
  const std::string_view s = Text(column);
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    Fail(column, "expected an integer, got '" + std::string(s) + "'");
  }
  return value;
}

std::int64_t CsvRow::SecondsAsNs(std::size_t column) const {
  const std::string_view s = Text(column);
  const std::size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? "" : s.substr(dot + 1);
  std::int64_t seconds = 0;
  const auto [ptr, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
  bool ok = !whole.empty() && ec == std::errc() && ptr == whole.data() + whole.size() &&
            seconds >= 0 && seconds < 9'000'000'000LL && fraction.size() <= 9;
  std::int64_t ns = 0;
  for (std::size_t i = 0; ok && i < 9; ++i) {
    const char digit = i < fraction.size() ? fraction[i] : '0';
    ok = digit >= '0' && digit <= '9';
    ns = ns * 10 + (digit - '0');
  }
  if (!ok) Fail(column, "expected a timestamp in seconds (at most 9 decimals), got '" +
                            std::string(s) + "'");
  return seconds * 1'000'000'000LL + ns;
}

std::vector<CsvRow> ParseCsv(std::string_view text, std::string_view source, char separator) {
  std::vector<CsvRow> rows;
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    const std::string_view line = Trim(text.substr(start, end - start));
    start = end + 1;
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string_view> fields;
    std::size_t field_start = 0;
    while (true) {
      const std::size_t sep = line.find(separator, field_start);
      const std::string_view field =
          Trim(line.substr(field_start, sep == std::string_view::npos ? sep : sep - field_start));
      if (!(separator == ' ' && field.empty())) fields.push_back(field);
      if (sep == std::string_view::npos) break;
      field_start = sep + 1;
    }
    rows.emplace_back(source, line_number, std::move(fields));
  }
  return rows;
}

void ExpectCsvHeader(std::string_view text, std::string_view header, const std::string& source) {
  std::string_view first = text.substr(0, text.find('\n'));
  if (!first.empty() && first.back() == '\r') first.remove_suffix(1);
  if (first != header) {
    throw InputError(source + ":1: expected the header '" + std::string(header) + "'");
  }
}

}  // namespace semnav
