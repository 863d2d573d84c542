// CSV writing (RFC 4180) and the terminal progress line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "expect_error.h"
#include "hfgrid/core/csv.h"
#include "hfgrid/core/progress.h"

namespace hfgrid {
namespace {

// RFC 4180 §2: fields with commas, quotes or line breaks are quoted, inner quotes doubled; lines
// end in CRLF.
TEST(Csv, QuotesWhatRfc4180Requires) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field(""), "");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  CsvText t({"map", "note"});
  t.add_row({"Berlin_1_256.map", "reached, length 3"});
  t.add_row({"x", ""});
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.text(), "map,note\r\nBerlin_1_256.map,\"reached, length 3\"\r\nx,\r\n");
  test::expect_input_error([&] { t.add_row({"one"}); }, {"1 fields", "2 columns"});
}

// The shortest text that reads back to the same double, and names for the non-finite values.
TEST(Csv, NumbersReadBackExactly) {
  for (double v : {0.0, 1.0, -2.5, 0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, std::numbers::pi, 1e300}) {
    const std::string s = csv_number(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(csv_number(0.1), "0.1");
  EXPECT_EQ(csv_number(2.41421356), "2.41421356");
  EXPECT_EQ(csv_number(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(csv_number(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(0.4), "0s");
  EXPECT_EQ(format_duration(42), "42s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3720), "1h02m");
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(format_duration(NAN), "?");
}

// Redraws in place, at most every min_interval_s, always the last item, with a newline then.
TEST(Progress, RedrawsInPlaceAndEndsTheLine) {
  std::vector<std::string> lines;
  ProgressLine p("plan --scen", 4, [&](const std::string& s) { lines.push_back(s); });
  p.min_interval_s = 3600.0;
  p.update(1);
  p.update(2);  // within the interval: not drawn
  p.update(3);
  ASSERT_EQ(lines.size(), 1u);
  p.update(4);  // the last one is always drawn
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("\rplan --scen [", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("] 1/4 elapsed "), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(std::string(8, '#') + std::string(22, ' ') + "]"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].back(), '\n');
  EXPECT_NE(lines[1].find("[" + std::string(30, '#') + "] 4/4"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("ETA 0s"), std::string::npos) << lines[1];
  // A weighted fraction drives the bar and the ETA; before any work the ETA is unknown.
  std::vector<std::string> w;
  ProgressLine q("", 10, [&](const std::string& s) { w.push_back(s); });
  q.min_interval_s = 0.0;
  q.update(0, 0.0);
  EXPECT_NE(w.back().find("ETA ?"), std::string::npos) << w.back();
  q.update(1, 0.5);
  EXPECT_NE(w.back().find("[" + std::string(15, '#') + std::string(15, ' ') + "] 1/10"), std::string::npos)
      << w.back();
}

}  // namespace
}  // namespace hfgrid
