// Synthesizable-subset check of rtl/: fails when a source file uses floating point, new/delete,
// heap allocation functions or std containers outside `#ifndef __SYNTHESIS__` (or
// `#if !defined(__SYNTHESIS__)`) blocks. Comments and string/character literals are ignored;
// nested conditionals inside a test-only block stay test-only; `#else` of such a block is
// synthesizable again.
//
// Usage: rtl_subset_check [--expect N] DIR_OR_FILE...
//   exit 0 when the number of violations is 0 (or exactly N with --expect), 1 otherwise.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kForbiddenWords = {"float",  "double", "new",     "delete",
                                               "malloc", "calloc", "realloc", "free"};
const std::set<std::string> kContainers = {"vector",
                                           "deque",
                                           "list",
                                           "forward_list",
                                           "set",
                                           "multiset",
                                           "map",
                                           "multimap",
                                           "unordered_set",
                                           "unordered_multiset",
                                           "unordered_map",
                                           "unordered_multimap",
                                           "stack",
                                           "queue",
                                           "priority_queue",
                                           "array",
                                           "string",
                                           "basic_string",
                                           "valarray"};

/// Removes comments and the contents of string and character literals, keeping line breaks.
std::string strip(const std::string& src) {
  std::string out;
  out.reserve(src.size());
  enum { Code, Line, Block, Str, Chr } st = Code;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const char c = src[i], n = i + 1 < src.size() ? src[i + 1] : '\0';
    switch (st) {
      case Code:
        if (c == '/' && n == '/')
          st = Line, ++i;
        else if (c == '/' && n == '*')
          st = Block, ++i;
        else if (c == '"')
          st = Str, out += c;
        else if (c == '\'' && !(i > 0 && std::isxdigit(static_cast<unsigned char>(src[i - 1]))))
          st = Chr, out += c;
        else
          out += c;
        break;
      case Line:
        if (c == '\n') st = Code, out += c;
        break;
      case Block:
        if (c == '*' && n == '/')
          st = Code, ++i;
        else if (c == '\n')
          out += c;
        break;
      case Str:
        if (c == '\\')
          ++i;
        else if (c == '"')
          st = Code, out += c;
        else if (c == '\n')
          out += c;
        break;
      case Chr:
        if (c == '\\')
          ++i;
        else if (c == '\'')
          st = Code, out += c;
        break;
    }
  }
  return out;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool is_test_only_condition(const std::string& directive) {
  std::string d;
  for (char c : directive)
    if (!std::isspace(static_cast<unsigned char>(c))) d += c;
  return d == "#ifndef__SYNTHESIS__" || d == "#if!defined(__SYNTHESIS__)" || d == "#if!defined__SYNTHESIS__";
}

int check_file(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream buf;
  buf << in.rdbuf();
  std::istringstream lines(strip(buf.str()));
  // One entry per open conditional: is this level test-only, and was it test-only from its #if?
  struct Level {
    bool test_only;
    bool opened_test_only;
  };
  std::vector<Level> stack;
  auto in_test_only = [&] {
    for (const Level& l : stack)
      if (l.test_only) return true;
    return false;
  };
  int violations = 0, lineno = 0;
  std::string line;
  while (std::getline(lines, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (!t.empty() && t[0] == '#') {
      std::string d;
      for (char c : t.substr(1))
        if (!std::isspace(static_cast<unsigned char>(c)))
          d += c;
        else if (!d.empty())
          break;
      if (d.rfind("if", 0) == 0) {
        const bool to = is_test_only_condition(t);
        stack.push_back({to, to});
      } else if (d == "else" || d.rfind("elif", 0) == 0) {
        if (!stack.empty() && stack.back().opened_test_only) stack.back().test_only = false;
      } else if (d == "endif") {
        if (!stack.empty()) stack.pop_back();
      } else if (d == "include" && !in_test_only()) {
        for (const std::string& c : kContainers)
          if (t.find("<" + c + ">") != std::string::npos) {
            std::cerr << file.string() << ":" << lineno << ": container header <" << c
                      << "> in synthesizable code\n";
            ++violations;
          }
      }
      continue;
    }
    if (in_test_only()) continue;
    // Tokenise identifiers, remembering a preceding "std::".
    for (std::size_t i = 0; i < line.size();) {
      if (std::isalpha(static_cast<unsigned char>(line[i])) || line[i] == '_') {
        std::size_t j = i;
        while (j < line.size() && (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '_')) ++j;
        const std::string word = line.substr(i, j - i);
        const bool after_std = i >= 5 && line.compare(i - 5, 5, "std::") == 0;
        if (kForbiddenWords.count(word) != 0) {
          std::cerr << file.string() << ":" << lineno << ": '" << word << "' in synthesizable code\n";
          ++violations;
        } else if (after_std && kContainers.count(word) != 0) {
          std::cerr << file.string() << ":" << lineno << ": std::" << word << " in synthesizable code\n";
          ++violations;
        }
        i = j;
      } else if (std::isdigit(static_cast<unsigned char>(line[i]))) {
        // A floating-point literal (1.5, 1e3, .5f) is floating point too; integers are fine.
        std::size_t j = i;
        while (j < line.size() &&
               (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '.' || line[j] == '\'' ||
                ((line[j] == '+' || line[j] == '-') && (line[j - 1] == 'e' || line[j - 1] == 'E'))))
          ++j;
        const std::string lit = line.substr(i, j - i);
        const bool hex = lit.size() > 1 && (lit[1] == 'x' || lit[1] == 'X');
        if (!hex && (lit.find('.') != std::string::npos || lit.find_first_of("eE") != std::string::npos)) {
          std::cerr << file.string() << ":" << lineno << ": floating-point literal " << lit << "\n";
          ++violations;
        }
        i = j;
      } else {
        ++i;
      }
    }
  }
  return violations;
}

}  // namespace

int main(int argc, char* argv[]) {
  long expect = 0;
  std::vector<fs::path> roots;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--expect" && i + 1 < argc)
      expect = std::stol(argv[++i]);
    else
      roots.emplace_back(a);
  }
  if (roots.empty()) {
    std::cerr << "usage: rtl_subset_check [--expect N] DIR_OR_FILE...\n";
    return 2;
  }
  long violations = 0;
  unsigned files = 0;
  for (const fs::path& root : roots) {
    if (!fs::exists(root)) {
      std::cerr << root.string() << ": no such file or directory\n";
      return 2;
    }
    std::vector<fs::path> list;
    if (fs::is_directory(root)) {
      for (const auto& e : fs::recursive_directory_iterator(root)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file() && (ext == ".h" || ext == ".hpp" || ext == ".cpp" || ext == ".cc"))
          list.push_back(e.path());
      }
    } else {
      list.push_back(root);
    }
    for (const fs::path& f : list) {
      violations += check_file(f);
      ++files;
    }
  }
  std::cout << files << " files, " << violations << " violations (expected " << expect << ")\n";
  return violations == expect ? 0 : 1;
}
