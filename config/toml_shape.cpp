#include "config/toml_shape.hpp"

#include <fmt/format.h>

#include <vector>

#include "config/scenario_error.hpp"

namespace sortcheck::config {

namespace {

/// Walks TOML text outside strings and comments: what toml++ would recurse on, and what
/// TOML 1.0 allows there.
class Shape {
 public:
  Shape(std::string_view text, const std::string& origin) : text_(text), origin_(origin) {}

  void check() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '"' || c == '\'') {
        // TOML opens a string only where a key or a value begins; elsewhere (`a = 2"x`,
        // `[2, 1=="x"]`) toml++ reads on as a bare value and asks of each character whether
        // it is whitespace.
        if (!string_may_open())
          throw ScenarioError(origin_, line_, "a quote where no key or value begins");
        skip_string(c);
        last_ = c;
        continue;
      }
      if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') ++i_;
        continue;
      }
      if (c == '\n') ++line_;
      if (c == '[' || c == '{') {
        // Below the document's own scope, the brackets open now.
        if (scopes_.size() > max_toml_nesting) fail("arrays and tables nested more than {} deep");
        // A `[` where no value is due opens a table header; else an array or inline table.
        const Scope& at = scopes_.back();
        const bool header = c == '[' && (at.kind == 'k' ? !at.in_value : at.kind == 'h');
        scopes_.push_back({header ? 'h' : c == '[' ? 'a' : 't', false});
      } else if ((c == ']' || c == '}') && scopes_.size() > 1) {
        scopes_.pop_back();
      }
      update_value_state(c);
      // A dotted key's segments: a chain of dots up to the next `=`, separator or line end.
      if (c == '.') {
        if (++dots_ >= max_toml_nesting) fail("a dotted key of more than {} parts");
      } else if (c == '=' || c == ',' || c == '[' || c == ']' || c == '{' || c == '}' ||
                 c == '\n') {
        dots_ = 0;
      }
      // TOML admits other characters in strings and comments only; toml++ 3.3 can reach
      // undefined behaviour on some (`x = 1` followed by a Cyrillic letter).
      if (static_cast<unsigned char>(c) >= 0x80)
        throw ScenarioError(origin_, line_, "a non-ASCII character outside a string or a comment");
      // Blanks, and line ends inside an array, do not count: a value may follow them.
      const bool blank =
          c == ' ' || c == '\t' || c == '\r' || (c == '\n' && scopes_.back().kind == 'a');
      // Only a key/value pair's own `=` is where a value begins: any later one (`1==`) is
      // part of a bare value.
      if (!blank) last_ = c == '=' && !value_began_ ? '~' : c;
      value_began_ = false;
      ++i_;
    }
  }

 private:
  /// Whether a quote at this point would open a string in TOML: where a key begins (a line
  /// start, after `{` or `,` in an inline table, after `.` in a dotted key or header), where
  /// an array element begins (after `[` or `,`), or right after a pair's `=`.
  [[nodiscard]] bool string_may_open() const {
    const Scope& at = scopes_.back();
    switch (at.kind) {
      case 'a': return last_ == '[' || last_ == ',';
      case 'h': return last_ == '[' || last_ == '.';
      case 't': return at.in_value ? last_ == '=' : last_ == '{' || last_ == ',' || last_ == '.';
      default: return at.in_value ? last_ == '=' : last_ == '\n' || last_ == '.';
    }
  }

  /// Whether the pair being read is past its `=`: set by the first `=`, cleared where a new
  /// key begins (a line end at the top level, `,` in an inline table).
  void update_value_state(char c) {
    Scope& at = scopes_.back();
    if (at.kind == 'a' || at.kind == 'h') return;
    if (c == '=' && !at.in_value) {
      at.in_value = true;
      value_began_ = true;  // This `=` is the pair's own: a value may begin after it.
    } else if ((at.kind == 'k' && c == '\n') || (at.kind == 't' && c == ',')) {
      at.in_value = false;
    }
  }

  [[noreturn]] void fail(const char* what) const {
    throw ScenarioError(origin_, line_, fmt::format(fmt::runtime(what), max_toml_nesting));
  }

  /// Skips a basic ("), literal ('), or multi-line (""" or ''') string; an unterminated
  /// one ends the walk and is toml++'s to report.
  void skip_string(char quote) {
    const bool multi = text_.substr(i_, 3) == std::string_view(quote == '"' ? "\"\"\"" : "'''");
    i_ += multi ? 3 : 1;
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        if (!multi) return;  // toml++ reports the unterminated string.
        ++line_;
      }
      if (c == '\\' && quote == '"') {
        // After a backslash in a multi-line string toml++ asks whether what follows is
        // whitespace, and reaches undefined behaviour on some non-ASCII characters.
        std::size_t next = i_ + 1;
        while (multi && next < text_.size() &&
               std::string_view(" \t\r\n").find(text_[next]) != std::string_view::npos)
          ++next;
        if (multi && next < text_.size() && static_cast<unsigned char>(text_[next]) >= 0x80)
          throw ScenarioError(origin_, line_,
                              "a non-ASCII character after a backslash in a multi-line string");
        if (i_ + 1 < text_.size() && text_[i_ + 1] == '\n') ++line_;
        i_ += 2;
        continue;
      }
      if (c != quote) {
        ++i_;
        continue;
      }
      std::size_t run = 0;
      while (i_ < text_.size() && text_[i_] == quote) ++run, ++i_;
      if (!multi || run >= 3) return;  // A multi-line string ends at the last three quotes.
    }
  }

  std::string_view text_;
  const std::string& origin_;
  std::size_t i_ = 0;
  long line_ = 1;
  int dots_ = 0;
  char last_ = '\n';  // The last byte outside strings but blanks: whether a string may open.
  struct Scope {
    char kind;      ///< 'k' the document's top level, 'h' a table header, 'a' an array,
                    ///< 't' an inline table.
    bool in_value;  ///< ('k', 't') the pair being read is past its `=`.
  };
  /// The document's scope, then the open brackets, innermost last: their number less one
  /// is the nesting depth.
  std::vector<Scope> scopes_{{'k', false}};
  bool value_began_ = false;  ///< The byte just walked was a pair's own `=`.
};

}  // namespace

void check_toml_shape(std::string_view text, const std::string& origin) {
  if (text.size() > max_file_bytes)
    throw ScenarioError(
        origin, 0,
        fmt::format("{} bytes: files of at most {} bytes are read", text.size(), max_file_bytes));
  Shape(text, origin).check();
}

}  // namespace sortcheck::config
