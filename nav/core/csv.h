#pragma once
// A strict reader for the comma-separated files of a drive (EuRoC/ASL csv, TUM/KITTI text):
// every malformed row is an InputError naming "file:line: column N: why", never a silent
// zero. Lines starting with '#' are comments/headers; blank lines are skipped.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace semnav {

/// One data row: its fields and where it came from, with typed accessors that throw
/// InputError naming the file, line and column.
class CsvRow {
 public:
  CsvRow(std::string_view source, int line, std::vector<std::string_view> fields)
      : source_(source), line_(line), fields_(std::move(fields)) {}

  std::size_t size() const { return fields_.size(); }
  int line() const { return line_; }
  /// Throws unless the row has exactly n fields.
  void ExpectSize(std::size_t n) const;
  /// Finite double (NaN/inf rejected).
  double Double(std::size_t column) const;
  /// Integer; a trailing ".0" is not accepted.
  std::int64_t Int(std::size_t column) const;
  std::string_view Text(std::size_t column) const;
  /// A decimal seconds stamp ("1403636579.758555603") as exact nanoseconds, without going
  /// through double (which cannot hold 19 significant digits). At most 9 fraction digits.
  std::int64_t SecondsAsNs(std::size_t column) const;
  /// "source:line: column N: why".
  [[noreturn]] void Fail(std::size_t column, const std::string& why) const;
  [[noreturn]] void Fail(const std::string& why) const;

 private:
  std::string_view source_;
  int line_;
  std::vector<std::string_view> fields_;
};

/// Splits text into rows on '\n' (a '\r' before it is dropped) and fields on `separator`
/// (',' for EuRoC; ' ' for TUM/KITTI, where runs of spaces count as one). Fields are trimmed.
/// The views point into `text`, which must outlive the rows.
std::vector<CsvRow> ParseCsv(std::string_view text, std::string_view source, char separator = ',');

/// Throws InputError "source:1: expected the header '<header>'" unless the first line of
/// `text` (a trailing '\r' dropped) is exactly `header`.
void ExpectCsvHeader(std::string_view text, std::string_view header, const std::string& source);

}  // namespace semnav
