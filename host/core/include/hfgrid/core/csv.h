// Writing CSV tables (RFC 4180): one header, rows of fields, a field quoted when it holds a comma,
// a quote or a line break, lines ended by CRLF. For results users aggregate (`plan --scen --csv`).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace hfgrid {

/// A field as RFC 4180 §2 writes it: as is, or in double quotes with inner quotes doubled.
std::string csv_field(std::string_view text);
/// A number as a CSV field: the shortest text that reads back to the same double ("%.17g" at
/// most), "nan" / "inf" / "-inf" for the non-finite ones.
std::string csv_number(double value);

class CsvText {
 public:
  explicit CsvText(std::vector<std::string> header);
  /// Appends one row; InputError when it has a different number of fields than the header.
  void add_row(const std::vector<std::string>& fields);
  std::size_t rows() const { return rows_; }
  /// The table, lines ended by CRLF as RFC 4180 §2.1 says.
  const std::string& text() const { return text_; }

 private:
  void append(const std::vector<std::string>& fields);
  std::size_t columns_;
  std::size_t rows_ = 0;
  std::string text_;
};

/// Writes `data` to `path`, replacing it; InputError naming the file when that fails.
void write_text_file(const std::string& path, std::string_view data);

/// Whether paths `a` and `b` name one file: the same file when both exist (hard and symbolic
/// links included), else the same absolute path once `.`, `..` and symbolic links are resolved.
/// An output a command would write over one of its inputs is refused with it.
bool same_file(const std::string& a, const std::string& b);

}  // namespace hfgrid
