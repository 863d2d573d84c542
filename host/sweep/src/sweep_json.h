// The validation toolkit of the sweep config parser (private to hfgrid::sweep): typed getters
// that fail with an InputError naming the config file and the value's JSON path
// ("FILE: sweep.map[1].density: what").
#pragma once

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace hfgrid::sweep {

using json = nlohmann::json;

/// The config file being parsed: every failure names it.
class Ctx {
 public:
  explicit Ctx(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& jpath, const std::string& what) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Parses the config's text with parse_json_input (hfgrid/core/json_input.h): invalid JSON (with
/// its line), ill-formed UTF-8, a duplicate key or a number outside the range of a double is an
/// InputError naming the file and the JSON path the parser was at.
json parse_json(const Ctx& c, const std::string& text);

/// "a boolean", "an integer", "a string ("x")", ... for the messages.
std::string type_name(const json& v);
/// Fails on a key of `obj` that is not in `allowed`.
void check_keys(const Ctx& c, const json& obj, const std::string& jpath,
                const std::set<std::string>& allowed);
/// `v` as a non-empty list.
const json& require_list(const Ctx& c, const json& v, const std::string& jpath);
/// A scalar or a list of scalars, as a list.
std::vector<json> scalar_or_list(const Ctx& c, const json& v, const std::string& jpath);

std::int64_t get_int(const Ctx& c, const json& v, const std::string& jpath, std::int64_t lo, std::int64_t hi);
std::uint64_t get_seed(const Ctx& c, const json& v, const std::string& jpath);
double get_number(const Ctx& c, const json& v, const std::string& jpath);
bool get_bool(const Ctx& c, const json& v, const std::string& jpath);
std::string get_string(const Ctx& c, const json& v, const std::string& jpath);
/// A string that is printable text on one line: no control character (C0, DEL, C1) and no
/// Unicode line or paragraph separator. For every string that reaches a plot's script or data
/// file, where a line break would end a gnuplot string and start a command. (The parser has
/// already refused ill-formed UTF-8.)
std::string get_text(const Ctx& c, const json& v, const std::string& jpath);
/// A number, or "preset" (std::nullopt).
std::optional<double> get_number_or_preset(const Ctx& c, const json& v, const std::string& jpath);

/// Fails with "unknown WHAT "given" (expected a, b or c)".
[[noreturn]] void fail_choice(const Ctx& c, const std::string& jpath, const std::string& what,
                              const std::string& given, const std::vector<std::string_view>& names);
/// A string that is to_string(e) of one of `values`, as that value (fail_choice otherwise): the
/// names parsed are the names printed.
template <class E>
E get_choice(const Ctx& c, const json& v, const std::string& jpath, const std::string& what,
             std::initializer_list<E> values) {
  const std::string s = get_string(c, v, jpath);
  std::vector<std::string_view> names;
  for (E e : values) {
    if (s == to_string(e)) return e;
    names.push_back(to_string(e));
  }
  fail_choice(c, jpath, what, s, names);
}

/// "jpath[i]".
std::string idx(const std::string& jpath, std::size_t i);

/// A number as the keys and messages print it: %.17g, so that it reads back exactly.
std::string fmt(double x);

/// The list `sweep.<key>`, each element through one(value, jpath); `def` when the key is absent.
template <class T, class F>
std::vector<T> parse_list(const Ctx& c, const json& sweep, const std::string& key, std::vector<T> def,
                          F&& one) {
  if (!sweep.contains(key)) return def;
  const std::string jpath = "sweep." + key;
  const json& list = require_list(c, sweep[key], jpath);
  std::vector<T> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(one(list[i], idx(jpath, i)));
  return out;
}

}  // namespace hfgrid::sweep
