#include "hfgrid/core/json_input.h"

#include <algorithm>
#include <set>
#include <vector>

#include "hfgrid/core/error.h"

namespace hfgrid {

namespace {

using json = nlohmann::json;

/// Where the parser is, kept from its callback events: the path of the value being read
/// ("sweep.map[2].density"), or of the container when it is between values; and the keys each
/// open object has had so far, to refuse a second one of the same name.
class JsonPath {
 public:
  /// False (not thrown) when `parsed` is a key the innermost object already has.
  bool event(json::parse_event_t e, const json& parsed) {
    using E = json::parse_event_t;
    switch (e) {
      case E::object_start:
      case E::array_start: levels_.push_back({e == E::array_start, 0, "", {}}); break;
      case E::key: {
        Level& l = levels_.back();
        l.key = parsed.get<std::string>();
        if (!l.seen.insert(l.key).second) return false;
        break;
      }
      case E::object_end:
      case E::array_end:
        levels_.pop_back();
        value_done();
        break;
      case E::value: value_done(); break;
    }
    return true;
  }

  std::string str() const {
    std::string p;
    for (const Level& l : levels_) {
      if (l.array)
        p += "[" + std::to_string(l.index) + "]";
      else if (!l.key.empty())
        p += (p.empty() ? "" : ".") + l.key;
    }
    return p.empty() ? "(top level)" : p;
  }
  /// The key just refused, after event() returned false.
  const std::string& last_key() const { return levels_.back().key; }

 private:
  struct Level {
    bool array;
    std::size_t index;           ///< array: the element being read
    std::string key;             ///< object: the key whose value is being read ("" between values)
    std::set<std::string> seen;  ///< object: its keys so far
  };
  void value_done() {
    if (levels_.empty()) return;
    if (levels_.back().array)
      ++levels_.back().index;
    else
      levels_.back().key.clear();
  }
  std::vector<Level> levels_;
};

/// Thrown out of the parser's callback to stop at a duplicate key.
struct DuplicateKey {};

}  // namespace

json parse_json_input(const std::string& text, const std::string& path) {
  JsonPath at;
  try {
    return json::parse(text, [&at](int, json::parse_event_t e, json& parsed) {
      if (!at.event(e, parsed)) throw DuplicateKey{};
      return true;  // keep every value: the callback only watches
    });
  } catch (const DuplicateKey&) {
    throw InputError(
        where(path, 0, at.str() + ": duplicate key '" + at.last_key() + "' (JSON keys must be unique)"));
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset: turn it into a line for the message.
    long line = 1;
    for (std::size_t i = 0; i < std::min<std::size_t>(e.byte, text.size()); ++i)
      if (text[i] == '\n') ++line;
    throw InputError(where(path, line, at.str() + ": not valid JSON: " + e.what()));
  } catch (const json::out_of_range& e) {
    // A number literal beyond the largest double (nlohmann's error 406 quotes it).
    const std::string what = e.what();
    const std::size_t q0 = what.find('\''), q1 = what.rfind('\'');
    const std::string number = q0 < q1 && q1 != std::string::npos ? what.substr(q0 + 1, q1 - q0 - 1) : what;
    throw InputError(where(
        path, 0, at.str() + ": the number " + number + " is outside the range of a double (|x| <= 1.8e308)"));
  }
}

}  // namespace hfgrid
