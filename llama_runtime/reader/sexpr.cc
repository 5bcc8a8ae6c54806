#include "llama_runtime/reader/sexpr.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "engine/common/error.h"

namespace lama::sexpr {
namespace {

bool IsDelimiter(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || c == '(' || c == ')' || c == '[' ||
         c == ']' || c == '"' || c == ';' || c == '\'';
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// Parses a Lisp number: optional sign, digits with an optional '.', optional exponent. "90." and
// ".5" are numbers; "+", "-", "1+", "+$" are symbols. A number beyond a double's range sets
// `*out_of_range` and returns false.
bool ParseNumber(std::string_view s, double* out, bool* out_of_range) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  if (i != s.size()) return false;
  std::string copy(s);
  if (!copy.empty() && copy.back() == '.') copy.push_back('0');
  if (copy[0] == '+') copy.erase(0, 1);
  char* end = nullptr;
  double value = std::strtod(copy.c_str(), &end);
  if (end == nullptr || *end != '\0') return false;
  if (!std::isfinite(value)) {
    *out_of_range = true;
    return false;
  }
  *out = value;
  return true;
}

class Reader {
 public:
  Reader(std::string_view text, const TextOrigin& origin, const ReadLimits& limits)
      : text_(text), origin_(origin), limits_(limits) {}

  std::vector<Node> ReadAllForms() {
    std::vector<Node> forms;
    for (;;) {
      SkipSpaceAndComments();
      if (AtEnd()) break;
      forms.push_back(ReadForm(0));
    }
    return forms;
  }

 private:
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return text_[pos_]; }

  SourceLocation Here() const {
    SourceLocation loc;
    loc.file = origin_.file;
    loc.line = origin_.first_line + line_;
    int base = 1;
    if (static_cast<std::size_t>(line_) < origin_.line_start_cols.size()) {
      base = origin_.line_start_cols[static_cast<std::size_t>(line_)];
    } else if (line_ == 0) {
      base = origin_.first_col;
    }
    loc.col = base + col_;
    return loc;
  }

  void Advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      col_ = 0;
    } else {
      ++col_;
    }
    ++pos_;
  }

  void SkipSpaceAndComments() {
    while (!AtEnd()) {
      char c = Peek();
      if (c == ';') {
        while (!AtEnd() && Peek() != '\n') Advance();
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        Advance();
      } else {
        break;
      }
    }
  }

  void CountNode(const SourceLocation& loc) {
    if (++nodes_ > limits_.max_nodes) {
      throw InputError(loc, "too many forms (more than " + std::to_string(limits_.max_nodes) + ")");
    }
  }

  Node ReadForm(std::size_t depth) {
    SkipSpaceAndComments();
    SourceLocation loc = Here();
    if (AtEnd()) throw InputError(loc, "unexpected end of text: expected a form");
    CountNode(loc);
    char c = Peek();
    if (c == '(' || c == '[') return ReadList(depth, loc);
    if (c == ')' || c == ']') {
      throw InputError(loc, std::string("unexpected '") + c + "' with no matching opening bracket");
    }
    if (c == '\'') {
      Advance();
      SkipSpaceAndComments();
      if (AtEnd() || Peek() == ')' || Peek() == ']') {
        throw InputError(loc, "quote ' must be followed by a form");
      }
      if (depth + 1 > limits_.max_depth) {
        throw InputError(loc, "forms nested too deeply (more than " +
                                  std::to_string(limits_.max_depth) + " levels)");
      }
      Node quoted;
      quoted.kind = Kind::kList;
      quoted.loc = loc;
      Node q = Symbol("QUOTE");
      q.loc = loc;
      quoted.items.push_back(std::move(q));
      quoted.items.push_back(ReadForm(depth + 1));
      return quoted;
    }
    if (c == '"') return ReadString(loc);
    return ReadAtom(loc);
  }

  Node ReadList(std::size_t depth, const SourceLocation& open_loc) {
    if (depth + 1 > limits_.max_depth) {
      throw InputError(open_loc, "forms nested too deeply (more than " +
                                     std::to_string(limits_.max_depth) + " levels)");
    }
    char open = Peek();
    char close = open == '(' ? ')' : ']';
    Advance();
    Node list;
    list.kind = Kind::kList;
    list.bracket = open == '[';
    list.loc = open_loc;
    for (;;) {
      SkipSpaceAndComments();
      if (AtEnd()) {
        throw InputError(open_loc, std::string("unclosed '") + open + "': no matching '" + close +
                                       "' before the end of the text");
      }
      char c = Peek();
      if (c == ')' || c == ']') {
        if (c != close) {
          throw InputError(Here(), std::string("'") + c + "' closes the '" + open + "' opened at " +
                                       open_loc.ToString() + "; expected '" + close + "'");
        }
        Advance();
        return list;
      }
      list.items.push_back(ReadForm(depth + 1));
    }
  }

  // An unterminated string is reported where it opens; when an earlier string ran over lines,
  // its closing quote is more likely the one missing (the quotes after it paired up wrongly).
  [[noreturn]] void Unterminated(const SourceLocation& loc) const {
    std::string message = "unterminated string: no closing '\"'";
    if (multiline_string_.line > 0) {
      message += "; the string opened at " + std::to_string(multiline_string_.line) + ":" +
                 std::to_string(multiline_string_.col) + " runs over " +
                 std::to_string(multiline_string_lines_ + 1) +
                 " lines: is its closing quote missing?";
    }
    throw InputError(loc, message);
  }

  Node ReadString(const SourceLocation& loc) {
    Advance();  // opening quote
    const int first_line = line_;
    std::string value;
    for (;;) {
      if (AtEnd()) Unterminated(loc);
      char c = Peek();
      if (c == '"') {
        Advance();
        break;
      }
      if (c == '\\') {
        Advance();
        if (AtEnd()) Unterminated(loc);
        char e = Peek();
        switch (e) {
          case 'n':
            value.push_back('\n');
            break;
          case 't':
            value.push_back('\t');
            break;
          case '"':
            value.push_back('"');
            break;
          case '\\':
            value.push_back('\\');
            break;
          default:
            throw InputError(Here(), std::string("unknown escape '\\") + e +
                                         "' in string (known: \\\" \\\\ \\n \\t)");
        }
        Advance();
        continue;
      }
      value.push_back(c);
      Advance();
    }
    if (line_ > first_line && multiline_string_.line == 0) {
      multiline_string_ = loc;
      multiline_string_lines_ = line_ - first_line;
    }
    Node node;
    node.kind = Kind::kString;
    node.text = std::move(value);
    node.loc = loc;
    return node;
  }

  Node ReadAtom(const SourceLocation& loc) {
    std::size_t start = pos_;
    while (!AtEnd() && !IsDelimiter(Peek())) {
      unsigned char uc = static_cast<unsigned char>(Peek());
      if (uc < 0x20 || uc == 0x7f) {
        throw InputError(Here(), "control character " + std::to_string(uc) + " in a symbol");
      }
      Advance();
    }
    std::string_view token = text_.substr(start, pos_ - start);
    Node node;
    node.loc = loc;
    node.spelling = std::string(token);
    double value = 0;
    bool out_of_range = false;
    if (ParseNumber(token, &value, &out_of_range)) {
      node.kind = Kind::kNumber;
      node.number = value;
      node.text = node.spelling;
    } else if (out_of_range) {
      throw InputError(loc, "number " + std::string(token) +
                                " is out of range (a double holds magnitudes up to 1.8e308)");
    } else {
      node.kind = Kind::kSymbol;
      node.text = Upper(token);
    }
    return node;
  }

  std::string_view text_;
  const TextOrigin& origin_;
  const ReadLimits& limits_;
  std::size_t pos_ = 0;
  int line_ = 0;
  int col_ = 0;
  std::size_t nodes_ = 0;
  SourceLocation multiline_string_;  // the first string that ran over lines (line 0: none)
  int multiline_string_lines_ = 0;
};

void AppendString(const Node& node, std::string* out) {
  switch (node.kind) {
    case Kind::kSymbol:
      *out += node.text;
      return;
    case Kind::kNumber:
      *out += node.spelling.empty() ? node.text : node.spelling;
      return;
    case Kind::kString: {
      out->push_back('"');
      for (char c : node.text) {
        if (c == '"' || c == '\\') out->push_back('\\');
        if (c == '\n') {
          *out += "\\n";
          continue;
        }
        out->push_back(c);
      }
      out->push_back('"');
      return;
    }
    case Kind::kList: {
      if (node.items.size() == 2 && node.items[0].IsSymbol("QUOTE") && !node.bracket) {
        out->push_back('\'');
        AppendString(node.items[1], out);
        return;
      }
      out->push_back(node.bracket ? '[' : '(');
      for (std::size_t i = 0; i < node.items.size(); ++i) {
        if (i > 0) out->push_back(' ');
        AppendString(node.items[i], out);
      }
      out->push_back(node.bracket ? ']' : ')');
      return;
    }
  }
}

}  // namespace

std::string_view Node::Head() const {
  if (kind != Kind::kList || items.empty() || !items[0].IsSymbol()) return {};
  return items[0].text;
}

std::string Node::ToString() const {
  std::string out;
  AppendString(*this, &out);
  return out;
}

std::vector<Node> ReadAll(std::string_view text, const TextOrigin& origin,
                          const ReadLimits& limits) {
  Reader reader(text, origin, limits);
  return reader.ReadAllForms();
}

std::vector<Node> ReadAll(std::string_view text, const std::string& file) {
  TextOrigin origin;
  origin.file = file;
  return ReadAll(text, origin);
}

Node ReadOne(std::string_view text, const TextOrigin& origin, const ReadLimits& limits) {
  std::vector<Node> forms = ReadAll(text, origin, limits);
  if (forms.empty()) {
    SourceLocation loc{origin.file, origin.first_line, origin.first_col};
    throw InputError(loc, "expected one form, found nothing");
  }
  if (forms.size() > 1) {
    throw InputError(forms[1].loc, "expected one form, found more after the first");
  }
  return std::move(forms[0]);
}

Node Symbol(std::string_view name) {
  Node n;
  n.kind = Kind::kSymbol;
  n.text = Upper(name);
  n.spelling = std::string(name);
  return n;
}

Node Number(double value) {
  Node n;
  n.kind = Kind::kNumber;
  n.number = value;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  // Shortest round-trip spelling.
  for (int prec = 1; prec <= 17; ++prec) {
    char trial[64];
    std::snprintf(trial, sizeof trial, "%.*g", prec, value);
    if (std::strtod(trial, nullptr) == value) {
      std::snprintf(buf, sizeof buf, "%s", trial);
      break;
    }
  }
  n.text = buf;
  n.spelling = buf;
  return n;
}

Node String(std::string_view value) {
  Node n;
  n.kind = Kind::kString;
  n.text = std::string(value);
  return n;
}

Node List(std::vector<Node> items) {
  Node n;
  n.kind = Kind::kList;
  n.items = std::move(items);
  return n;
}

}  // namespace lama::sexpr
