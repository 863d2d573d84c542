// JSON read from files (sweep configs, arm workspace boxes): parsed by nlohmann-json, strictly.
// RFC 8259 §4 leaves duplicate names undefined and nlohmann keeps the last silently; here a
// duplicate key is bad input, like invalid JSON, ill-formed UTF-8 (§8.1) or a number beyond the
// range of a double.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace hfgrid {

/// Parses `text`, the contents of `path`. InputError, each naming the file and the JSON path the
/// parser was at ("sweep.map[2].density", "(top level)"):
/// - "FILE:LINE: PATH: not valid JSON: ..." for a syntax error or ill-formed UTF-8;
/// - "FILE: PATH: duplicate key 'K'" for a key given twice in one object;
/// - "FILE: PATH: the number N is outside the range of a double (|x| <= 1.8e308)".
nlohmann::json parse_json_input(const std::string& text, const std::string& path);

}  // namespace hfgrid
