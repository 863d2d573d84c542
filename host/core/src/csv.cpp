#include "hfgrid/core/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "hfgrid/core/error.h"
#include "io_util.h"

namespace hfgrid {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

CsvText::CsvText(std::vector<std::string> header) : columns_(header.size()) { append(header); }

void CsvText::add_row(const std::vector<std::string>& fields) {
  if (fields.size() != columns_)
    throw InputError("CSV row of " + std::to_string(fields.size()) + " fields for " +
                     std::to_string(columns_) + " columns");
  append(fields);
  ++rows_;
}

void CsvText::append(const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) text_ += ',';
    text_ += csv_field(fields[i]);
  }
  text_ += "\r\n";
}

void write_text_file(const std::string& path, std::string_view data) { io::write_file(path, data); }

bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  const auto canon = [](const std::string& p) {
    std::error_code e;
    const fs::path c = fs::weakly_canonical(p, e);
    return e ? fs::absolute(p, e).lexically_normal() : c;
  };
  return canon(a) == canon(b);
}

}  // namespace hfgrid
