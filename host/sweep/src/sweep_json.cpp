// The validation toolkit of the sweep config parser (sweep_json.h).
#include "sweep_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hfgrid/core/error.h"
#include "hfgrid/core/json_input.h"

namespace hfgrid::sweep {

void Ctx::fail(const std::string& jpath, const std::string& what) const {
  throw InputError(where(path_, 0, jpath + ": " + what));
}

json parse_json(const Ctx& c, const std::string& text) { return parse_json_input(text, c.path()); }

std::string type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string (\"" + v.get<std::string>() + "\")";
  if (v.is_array()) return "a list";
  return "an object";
}

void check_keys(const Ctx& c, const json& obj, const std::string& jpath,
                const std::set<std::string>& allowed) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!allowed.count(it.key())) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      c.fail(jpath.empty() ? it.key() : jpath + "." + it.key(), "unknown key (allowed here: " + list + ")");
    }
  }
}

const json& require_list(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_array())
    c.fail(jpath, "expected a list (e.g. [" + std::string("...") + "]), got " + type_name(v));
  if (v.empty()) c.fail(jpath, "empty list: a sweep dimension needs at least one value");
  return v;
}

std::vector<json> scalar_or_list(const Ctx& c, const json& v, const std::string& jpath) {
  if (v.is_array()) {
    if (v.empty()) c.fail(jpath, "empty list: give at least one value");
    return std::vector<json>(v.begin(), v.end());
  }
  return {v};
}

std::int64_t get_int(const Ctx& c, const json& v, const std::string& jpath, std::int64_t lo,
                     std::int64_t hi) {
  if (!(v.is_number_integer() || v.is_number_unsigned()))
    c.fail(jpath, "expected an integer, got " + type_name(v));
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    c.fail(jpath, std::to_string(v.get<std::uint64_t>()) + " is out of range [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
  const std::int64_t x = v.get<std::int64_t>();
  if (x < lo || x > hi)
    c.fail(jpath,
           std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::uint64_t get_seed(const Ctx& c, const json& v, const std::string& jpath) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) {
    if (v.get<std::int64_t>() < 0) c.fail(jpath, "a seed must be >= 0");
    return static_cast<std::uint64_t>(v.get<std::int64_t>());
  }
  c.fail(jpath, "expected a non-negative integer seed, got " + type_name(v));
}

double get_number(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_number()) c.fail(jpath, "expected a number, got " + type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) c.fail(jpath, "must be finite (within the range of a double, |x| <= 1.8e308)");
  return x;
}

bool get_bool(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_boolean()) c.fail(jpath, "expected true or false, got " + type_name(v));
  return v.get<bool>();
}

std::string get_string(const Ctx& c, const json& v, const std::string& jpath) {
  if (!v.is_string()) c.fail(jpath, "expected a string, got " + type_name(v));
  return v.get<std::string>();
}

std::string get_text(const Ctx& c, const json& v, const std::string& jpath) {
  const std::string s = get_string(c, v, jpath);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto b = static_cast<unsigned char>(s[i]);
    const auto next = [&](std::size_t k) {
      return i + k < s.size() ? static_cast<unsigned char>(s[i + k]) : 0u;
    };
    unsigned code = 0;  // a code point that is not printable text, else 0
    if (b < 0x20 || b == 0x7f)
      code = b;  // C0 controls (newline, tab, ...) and DEL
    else if (b == 0xc2 && next(1) >= 0x80 && next(1) <= 0x9f)
      code = next(1);  // C1 controls U+0080..U+009F (NEL among them)
    else if (b == 0xe2 && next(1) == 0x80 && (next(2) == 0xa8 || next(2) == 0xa9))
      code = 0x2000u + (next(2) - 0x80u);  // U+2028 line and U+2029 paragraph separator
    if (code == 0) continue;
    char buf[80];
    std::snprintf(buf, sizeof buf, "U+%04X at byte %zu", code, i);
    c.fail(jpath, std::string("contains the ") + (code >= 0x2000 ? "line break " : "control character ") +
                      buf + ": text for plots must be printable UTF-8 on one line");
  }
  return s;
}

std::optional<double> get_number_or_preset(const Ctx& c, const json& v, const std::string& jpath) {
  if (v.is_string()) {
    if (v.get<std::string>() == "preset") return std::nullopt;
    c.fail(jpath, "expected a number or \"preset\", got " + type_name(v));
  }
  return get_number(c, v, jpath);
}

std::string idx(const std::string& jpath, std::size_t i) { return jpath + "[" + std::to_string(i) + "]"; }

void fail_choice(const Ctx& c, const std::string& jpath, const std::string& what, const std::string& given,
                 const std::vector<std::string_view>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i]);
  c.fail(jpath, "unknown " + what + " \"" + given + "\" (expected " + list + ")");
}

std::string fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace hfgrid::sweep
