// Issue 11: small, obvious code (STYLE.md), checked on the sources. No .cc file under backend/
// has more than kMaxFileLines lines, and no function body more than kMaxBodyLines: a function
// at namespace level or a method defined in a class (at namespace level or nested in one). The
// bodies of namespaces, classes, structs, unions and enums are not functions, nor are brace
// initializers (a table `= {...}`, `kName{...}`, a member's `x_{...}`). Comments, string and
// character literals (raw strings too) and preprocessor lines are blanked before the braces are
// counted. A failure names the file, the line where the function starts, its name and length.
//
// The scanner is a brace counter, not a parser: it knows C++ well enough for our sources (the
// ScannerOn* tests pin what it must tell apart). A file it misreads fails as "unbalanced".
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace tandem {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxFileLines = 600;
constexpr int kMaxBodyLines = 90;  // from the line of `{` to the line of `}`, both counted

fs::path Backend() { return fs::path(TANDEM_SOURCE_DIR) / "backend"; }

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool IsIdent(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// A ' that separates digits (1'000'000, 0xFF'FF) rather than opening a character literal.
bool IsDigitSeparator(const std::string& s, size_t i) {
  size_t j = i;
  while (j > 0 && (IsIdent(s[j - 1]) || s[j - 1] == '\'' || s[j - 1] == '.')) --j;
  return j < i && std::isdigit(static_cast<unsigned char>(s[j]));
}

/** `src` with comments, literals and preprocessor lines blanked (newlines kept). */
std::string Blank(const std::string& src) {
  std::string out = src;
  const size_t n = src.size();
  auto blank = [&](size_t from, size_t to) {
    for (size_t k = from; k < to && k < n; ++k)
      if (out[k] != '\n') out[k] = ' ';
  };
  bool line_start = true;  // only whitespace since the last newline
  for (size_t i = 0; i < n;) {
    const char c = src[i];
    if (c == '\n') {
      line_start = true;
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // a preprocessor line, with its continuations
      size_t e = i;
      while (e < n && (src[e] != '\n' || (e > 0 && src[e - 1] == '\\'))) ++e;
      blank(i, e);
      i = e;
      continue;
    }
    if (!std::isspace(static_cast<unsigned char>(c))) line_start = false;
    if (c == '/' && i + 1 < n && src[i + 1] == '/') {
      size_t e = src.find('\n', i);
      if (e == std::string::npos) e = n;
      blank(i, e);
      i = e;
    } else if (c == '/' && i + 1 < n && src[i + 1] == '*') {
      size_t e = src.find("*/", i + 2);
      e = e == std::string::npos ? n : e + 2;
      blank(i, e);
      i = e;
    } else if (c == '"' && i > 0 && src[i - 1] == 'R' &&
               (i < 2 || !IsIdent(src[i - 2]) || src[i - 2] == 'u' || src[i - 2] == 'L' ||
                src[i - 2] == 'U' || src[i - 2] == '8')) {
      // R"delim( ... )delim"
      const size_t open = src.find('(', i);
      const std::string delim = src.substr(i + 1, open - i - 1);
      size_t e = src.find(")" + delim + "\"", open);
      e = e == std::string::npos ? n : e + delim.size() + 2;
      blank(i, e);
      i = e;
    } else if (c == '"' || (c == '\'' && !IsDigitSeparator(src, i))) {
      size_t e = i + 1;
      while (e < n && src[e] != c && src[e] != '\n') e += src[e] == '\\' ? 2 : 1;
      e = std::min(n, e + 1);
      blank(i + 1, e - 1);  // keep the quotes: "" still reads as a literal
      i = e;
    } else {
      ++i;
    }
  }
  return out;
}

/** A function body found by Scan. */
struct Body {
  int start_line = 0;  ///< where its declaration starts (1-based)
  int open_line = 0;   ///< the line of its `{`
  int lines = 0;       ///< from `{` to `}`, both lines counted
  std::string name;
};

/** What Scan found in one file. */
struct ScanResult {
  std::vector<Body> bodies;
  std::string error;  ///< non-empty when the braces do not balance
};

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// Whether `what` occurs in `h` outside parentheses and brackets.
bool HasAtDepth0(const std::string& h, char what) {
  int depth = 0;
  for (char c : h) {
    if (depth == 0 && c == what) return true;
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
  }
  return false;
}

// Whether a declaration's text before its first '(' assigns (`T x = f(`, `auto f = [](`):
// an '=' outside template brackets, not part of an operator's name.
bool Assigns(const std::string& before_paren) {
  if (before_paren.find("operator") != std::string::npos) return false;
  int angle = 0;
  for (char c : before_paren) {
    if (c == '<') ++angle;
    if (c == '>') --angle;
    if (c == '=' && angle == 0) return true;
  }
  return false;
}

// The last identifier (with its qualifiers) before the first '(' of a declaration.
std::string FunctionName(const std::string& header) {
  const size_t paren = header.find('(');
  if (paren == std::string::npos) return "";
  std::string before = Trim(header.substr(0, paren));
  if (before.ends_with("operator")) before = Trim(header.substr(0, header.find('(', paren + 1)));
  static const std::regex kName(
      R"(((?:[A-Za-z_][A-Za-z_0-9]*\s*::\s*)*(?:operator\s*\S+|~?[A-Za-z_][A-Za-z_0-9]*))$)");
  std::smatch m;
  if (!std::regex_search(before, m, kName)) return "";
  std::string name = m[1].str();
  std::erase_if(name, [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
  return name;
}

enum class Kind { kScope, kClass, kFunction, kOpaque };

// What the `{` after `raw_header` opens, where the header is the code since the last `;` or
// scope brace (brace initializers within it kept as `{}`).
Kind Classify(const std::string& raw_header) {
  const std::string header = Trim(raw_header);
  static const std::regex kNamespace(R"((^|[^A-Za-z_0-9])(namespace|extern\s*"\s*"))");
  static const std::regex kEnum(R"((^|[^A-Za-z_0-9])enum([^A-Za-z_0-9]|$))");
  static const std::regex kClass(R"((^|[^A-Za-z_0-9])(class|struct|union)([^A-Za-z_0-9]|$))");
  if (std::regex_search(header, kNamespace)) return Kind::kScope;
  if (std::regex_search(header, kEnum)) return Kind::kOpaque;
  const bool has_paren = HasAtDepth0(header, '(');
  if (!has_paren) {  // a class, or `T kTable{...}`, `x_{...}`, `= {...}`
    return std::regex_search(header, kClass) ? Kind::kClass : Kind::kOpaque;
  }
  if (Assigns(header.substr(0, header.find('(')))) return Kind::kOpaque;
  if (header.ends_with("=") || header.ends_with(",")) return Kind::kOpaque;  // `f(x = {`
  // After the parameters: `)`, a qualifier, a trailing return type, or an initializer list
  // whose last member was braced (`b_{}`). A bare identifier (`, b_{`) opens a member's
  // brace initializer.
  const char last = header.back();
  if (last == ')' || last == '}' || last == '>') return Kind::kFunction;
  static const std::regex kQualifier(
      R"((^|[^A-Za-z_0-9])(const|override|final|noexcept|mutable|try|volatile)$)");
  if (std::regex_search(header, kQualifier)) return Kind::kFunction;
  const size_t close = header.rfind(')');
  if (header.find("->", close) != std::string::npos && header.find(':', close) == std::string::npos)
    return Kind::kFunction;
  return Kind::kOpaque;
}

/** The function bodies of `src` (a .cc file's text). */
ScanResult Scan(const std::string& src) {
  const std::string code = Blank(src);
  struct Open {
    Kind kind;
    int line;
    std::string header;  // the enclosing header, saved for opaque braces
    Body body;
  };
  std::vector<Open> stack;
  ScanResult result;
  std::string header;
  int header_line = 0;
  int line = 1;
  auto in_function = [&] {
    return std::any_of(stack.begin(), stack.end(), [](const Open& o) {
      return o.kind == Kind::kFunction || o.kind == Kind::kOpaque;
    });
  };
  for (size_t i = 0; i < code.size(); ++i) {
    const char c = code[i];
    if (c == '\n') ++line;
    if (in_function()) {  // only braces matter inside bodies and initializers
      if (c == '{') {
        stack.push_back({Kind::kOpaque, line, "", {}});
      } else if (c == '}') {
        Open o = std::move(stack.back());
        stack.pop_back();
        if (o.kind == Kind::kFunction) {
          o.body.lines = line - o.body.open_line + 1;
          result.bodies.push_back(o.body);
          header.clear();
        } else if (!in_function() && o.kind == Kind::kOpaque) {
          header = o.header + "{}";  // an initializer: the statement goes on
        }
      }
      continue;
    }
    if (c == ';') {
      header.clear();
    } else if (c == '{') {
      const Kind kind = Classify(header);
      Open o{kind, line, header, {}};
      if (kind == Kind::kFunction) {
        o.body.start_line = header_line;
        o.body.open_line = line;
        o.body.name = FunctionName(Trim(header));
      }
      stack.push_back(std::move(o));
      if (kind != Kind::kOpaque) header.clear();
    } else if (c == '}') {
      if (stack.empty()) {
        result.error = "line " + std::to_string(line) + ": '}' without '{'";
        return result;
      }
      stack.pop_back();
      header.clear();
    } else {
      if (header.find_first_not_of(" \t\r\n") == std::string::npos &&
          !std::isspace(static_cast<unsigned char>(c))) {
        header_line = line;
      }
      header += c;
      // An access specifier is not where a declaration starts.
      static const std::regex kAccessOnly(R"(^\s*(public|private|protected)\s*:$)");
      if (c == ':' && std::regex_match(header, kAccessOnly)) header.clear();
    }
  }
  if (!stack.empty())
    result.error = "the '{' of line " + std::to_string(stack.back().line) + " is never closed";
  return result;
}

std::vector<fs::path> BackendCcFiles() {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(Backend()))
    if (e.is_regular_file() && e.path().extension() == ".cc") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string Rel(const fs::path& p) {
  return "backend/" + fs::relative(p, Backend()).generic_string();
}

TEST(CodeSize, NoBackendFileIsTooLong) {
  const auto files = BackendCcFiles();
  ASSERT_GT(files.size(), 50u) << "backend/ sources not found under " << Backend();
  for (const fs::path& f : files) {
    const std::string text = ReadFile(f);
    const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    if (lines > kMaxFileLines)
      ADD_FAILURE() << Rel(f) << ": " << lines << " lines, more than " << kMaxFileLines
                    << " (STYLE.md: one concept per file; split it, private pieces in "
                       "internal_*.h/.cc)";
  }
}

TEST(CodeSize, NoBackendFunctionIsTooLong) {
  for (const fs::path& f : BackendCcFiles()) {
    const ScanResult r = Scan(ReadFile(f));
    if (!r.error.empty()) {
      ADD_FAILURE() << Rel(f) << ": unbalanced braces after blanking comments and literals ("
                    << r.error << "): fix the file or tests/common/code_size_test.cc's scanner";
      continue;
    }
    for (const Body& b : r.bodies)
      if (b.lines > kMaxBodyLines)
        ADD_FAILURE() << Rel(f) << ":" << b.start_line << ": function " << b.name << " spans "
                      << b.lines << " lines (its body, lines " << b.open_line << " to "
                      << b.open_line + b.lines - 1 << "), more than " << kMaxBodyLines
                      << " (STYLE.md: functions of about 40 lines; split it into named helpers)";
  }
}

// The scanner on a fixture with what it must tell apart.
TEST(CodeSize, ScannerOnFixture) {
  const std::string src = R"fixture(#include "x.h"
#define BLOCK(x) { x; }
namespace a {
namespace {
// a comment with a brace {
const std::map<std::string, int> kTable = {
    {"one", 1},
    {"two", 2},
};
struct Point { double x{0}; double y = 0; };
enum class Color { kRed, kGreen };
int Free(int x) {
  const char* s = "}}}";
  const char q = '}';
  const int big = 1'000'000;
  return x + s[0] + q + big;
}
}  // namespace

class Widget : public Base<int, char> {
 public:
  explicit Widget(int n) : n_(n), v_{n, n} {
    n_ = 2;
  }
  int Get() const override { return n_; }
  auto Sum() const -> int {
    return n_;
  }
 private:
  struct Inner { int Twice(int k) const { return 2 * k; } };
  int n_{0};
  std::vector<int> v_;
};

/* block comment { */
void Widget2::Run(const std::function<void()>& f) {
  auto raw = R"x(not a } brace)x";
  f();
}
extern "C" {
int CFunction(void) { return 0; }
}
}  // namespace a
)fixture";
  const ScanResult r = Scan(src);
  ASSERT_EQ(r.error, "");
  std::vector<std::string> names;
  for (const Body& b : r.bodies) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Free", "Widget", "Get", "Sum", "Twice",
                                             "Widget2::Run", "CFunction"}));
  ASSERT_EQ(r.bodies.size(), 7u);
  EXPECT_EQ(r.bodies[0].start_line, 12);  // Free
  EXPECT_EQ(r.bodies[0].lines, 6);
  EXPECT_EQ(r.bodies[1].start_line, 22);  // the constructor, its initializer list braced
  EXPECT_EQ(r.bodies[1].lines, 3);
  EXPECT_EQ(r.bodies[3].lines, 3);  // Sum, a trailing return type
  EXPECT_EQ(r.bodies[5].start_line, 36);
  EXPECT_EQ(r.bodies[5].lines, 4);
}

TEST(CodeSize, ScannerFindsALongFunction) {
  std::string src = "namespace a {\nvoid Long(int x) {\n";
  for (int i = 0; i < kMaxBodyLines; ++i) src += "  x += " + std::to_string(i) + ";\n";
  src += "}\n}  // namespace a\n";
  const ScanResult r = Scan(src);
  ASSERT_EQ(r.error, "");
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_EQ(r.bodies[0].name, "Long");
  EXPECT_EQ(r.bodies[0].start_line, 2);
  EXPECT_EQ(r.bodies[0].lines, kMaxBodyLines + 2);
  EXPECT_GT(r.bodies[0].lines, kMaxBodyLines);
}

TEST(CodeSize, ScannerReportsUnbalancedBraces) {
  EXPECT_NE(Scan("namespace a {\nvoid F() {\n").error, "");
  EXPECT_NE(Scan("}\n").error, "");
}

}  // namespace
}  // namespace tandem
