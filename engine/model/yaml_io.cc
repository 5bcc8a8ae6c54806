#include "engine/model/yaml_io.h"

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/common/text.h"
#include "engine/common/units.h"

namespace lama::yaml {
namespace {

// Checks a document as it is parsed, before yaml-cpp builds its tree:
// - counts the nodes it would have with every alias expanded, without expanding anything: each
//   anchored node records its expanded size and an alias adds that size;
// - refuses a mapping that has a key twice (yaml-cpp keeps the first and drops the second, so a
//   value written twice would be read silently as the first one).
class PreParseChecker : public YAML::EventHandler {
 public:
  PreParseChecker(std::size_t limit, const std::string& file) : limit_(limit), file_(file) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Child(mark, nullptr);
    Leaf(mark, anchor, 1);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Child(mark, nullptr);
    auto it = sizes_.find(anchor);
    Leaf(mark, YAML::NullAnchor, it == sizes_.end() ? 1.0 : it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    Child(mark, &value);
    Leaf(mark, anchor, 1);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Child(mark, nullptr);
    Open(mark, anchor, false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Child(mark, nullptr);
    Open(mark, anchor, true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Collection {
    YAML::anchor_t anchor;
    double size;
    bool map;
    bool at_key = true;                      // maps: the next child is a key
    std::map<std::string, YAML::Mark> keys;  // maps: the scalar keys seen, where
  };
  static SourceLocation At(const std::string& file, const YAML::Mark& mark) {
    return SourceLocation{file, mark.line + 1, mark.column + 1};
  }
  // A node begins inside the innermost collection: in a map, keys and values alternate.
  void Child(const YAML::Mark& mark, const std::string* scalar) {
    if (stack_.empty() || !stack_.back().map) return;
    Collection& c = stack_.back();
    const bool key = c.at_key;
    c.at_key = !c.at_key;
    if (!key || scalar == nullptr) return;
    const auto [it, fresh] = c.keys.emplace(*scalar, mark);
    if (!fresh) {
      throw InputError(At(file_, mark), "duplicate key '" + *scalar +
                                            "' in this mapping (first at line " +
                                            std::to_string(it->second.line + 1) + ", column " +
                                            std::to_string(it->second.column + 1) +
                                            "): a key may appear once; remove one of them");
    }
  }
  void Add(const YAML::Mark& mark, double n) {
    total_ += n;
    if (!stack_.empty()) stack_.back().size += n;
    if (total_ > static_cast<double>(limit_)) {
      throw InputError(At(file_, mark),
                       "YAML anchors and aliases expand this document beyond " +
                           std::to_string(limit_) +
                           " nodes; refusing it (an alias bomb, or a file too large to be a "
                           "LAMA description)");
    }
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, double n) {
    Add(mark, n);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = n;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    Add(mark, 1);
    stack_.push_back({anchor, 1, map, true, {}});
  }
  void Close() {
    if (stack_.empty()) return;
    const Collection& done = stack_.back();
    if (done.anchor != YAML::NullAnchor) sizes_[done.anchor] = done.size;
    // The collection's own nodes were already added to the parent as they arrived; only the
    // size (for later aliases) is recorded here.
    stack_.pop_back();
  }

  std::size_t limit_;
  const std::string& file_;
  double total_ = 0;
  std::vector<Collection> stack_;
  std::map<YAML::anchor_t, double> sizes_;
};

// Parses a plain decimal number (no trailing junk, finite).
std::optional<double> ParsePlainNumber(std::string_view text) {
  std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  // YAML spellings of special floats are refused by the callers' messages below.
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0') return std::nullopt;
  return v;
}

std::string DescribeBad(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return "an infinite value";
  if (v == 0) return "zero";
  if (v < 0) return "a negative value";
  return "a valid value";
}

}  // namespace

SourceLocation Document::Where(const YAML::Node& node) const {
  SourceLocation loc;
  loc.file = path;
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) {
      loc.line = m.line + 1;
      loc.col = m.column + 1;
    }
  }
  return loc;
}

SourceLocation Document::Where(const YAML::Node& node, const YAML::Node& fallback) const {
  SourceLocation loc = Where(node);
  if (loc.line == 0) return Where(fallback);
  return loc;
}

void Document::Fail(const YAML::Node& node, const std::string& message) const {
  throw InputError(Where(node), message);
}

std::filesystem::path Document::Resolve(const std::string& relative) const {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return p;
  return dir / p;
}

Document LoadText(const std::string& text, const std::string& name,
                  const std::filesystem::path& dir, const LoadLimits& limits) {
  Document doc;
  doc.path = name;
  doc.dir = dir;
  doc.text = text;
  if (text.size() > limits.max_bytes) {
    throw InputError(SourceLocation{name, 0, 0}, "file is larger than " +
                                                     std::to_string(limits.max_bytes >> 20) +
                                                     " MiB; not a LAMA description");
  }
  try {
    {
      std::istringstream in(text);
      YAML::Parser parser(in);
      PreParseChecker counter(limits.max_expanded_nodes, doc.path);
      int documents = 0;
      while (parser.HandleNextDocument(counter)) {
        if (++documents > 1) {
          throw InputError(SourceLocation{name, 0, 0},
                           "file holds more than one YAML document ('---'); LAMA files hold one");
        }
      }
    }
    doc.root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(SourceLocation{name, e.mark.line + 1, e.mark.column + 1},
                     "invalid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    SourceLocation loc{name, 0, 0};
    if (e.mark.line >= 0) loc = SourceLocation{name, e.mark.line + 1, e.mark.column + 1};
    throw InputError(loc, "invalid YAML: " + e.msg);
  }
  if (!doc.root.IsDefined() || doc.root.IsNull()) {
    throw InputError(SourceLocation{name, 1, 1}, "file is empty: expected a YAML mapping");
  }
  if (!doc.root.IsMap()) doc.Fail(doc.root, "expected a YAML mapping at the top of the file");
  if (YAML::Node units = doc.root["units"]; units.IsDefined()) {
    if (!units.IsScalar()) doc.Fail(units, "units: expected 'in' or 'mm'");
    const std::string u = ToLower(units.Scalar());
    if (u == "in" || u == "inch" || u == "inches") {
      doc.unit = LengthUnit::kInch;
    } else if (u == "mm") {
      doc.unit = LengthUnit::kMillimeter;
    } else {
      doc.Fail(units, "units: expected 'in' or 'mm', got '" + units.Scalar() + "'");
    }
  }
  return doc;
}

Document LoadFile(const std::string& path, const LoadLimits& limits) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(SourceLocation{path, 0, 0}, "no such file");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(SourceLocation{path, 0, 0}, "is a directory, expected a YAML file");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > limits.max_bytes) {
    throw InputError(SourceLocation{path, 0, 0}, "file is larger than " +
                                                     std::to_string(limits.max_bytes >> 20) +
                                                     " MiB; not a LAMA description");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  return LoadText(buffer.str(), path, dir, limits);
}

void CheckKeys(const Document& doc, const YAML::Node& node, std::string_view what,
               std::initializer_list<std::string_view> allowed) {
  if (!node.IsMap()) doc.Fail(node, std::string(what) + ": expected a mapping");
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) doc.Fail(kv.first, std::string(what) + ": keys must be plain names");
    const std::string& key = kv.first.Scalar();
    bool known = false;
    for (std::string_view a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) {
        if (!list.empty()) list += ", ";
        list += a;
      }
      doc.Fail(kv.first,
               "unknown key '" + key + "' in " + std::string(what) + "; expected one of: " + list);
    }
  }
}

YAML::Node Required(const Document& doc, const YAML::Node& map, std::string_view key,
                    std::string_view what) {
  if (!map.IsMap()) doc.Fail(map, std::string(what) + ": expected a mapping");
  YAML::Node v = map[std::string(key)];
  if (!v.IsDefined()) {
    doc.Fail(map, std::string(what) + ": missing key '" + std::string(key) + "'");
  }
  return v;
}

YAML::Node Optional(const YAML::Node& map, std::string_view key) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  return map[std::string(key)];
}

std::string GetString(const Document& doc, const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) doc.Fail(node, std::string(what) + ": expected a text value");
  return node.Scalar();
}

std::string GetName(const Document& doc, const YAML::Node& node, std::string_view what) {
  std::string s = GetString(doc, node, what);
  if (s.empty()) doc.Fail(node, std::string(what) + ": expected a name, got an empty value");
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '(' || c == ')' || c == '[' ||
        c == ']' || c == '"' || c == ';' || c == '\'') {
      doc.Fail(node, std::string(what) + ": '" + s +
                         "' is not a valid name (no spaces, brackets, quotes or ';')");
    }
    if (std::isdigit(static_cast<unsigned char>(s[0]))) {
      doc.Fail(node, std::string(what) + ": '" + s + "' is not a valid name (starts with a digit)");
    }
  }
  return ToUpper(s);
}

double GetNumber(const Document& doc, const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) doc.Fail(node, std::string(what) + ": expected a number");
  const std::string t = ToLower(Trim(node.Scalar()));
  if (t == ".nan" || t == "nan")
    doc.Fail(node, std::string(what) + ": expected a finite number, got NaN");
  if (t == ".inf" || t == "-.inf" || t == "+.inf" || t == "inf" || t == "-inf") {
    doc.Fail(node, std::string(what) + ": expected a finite number, got an infinite value");
  }
  std::optional<double> v = ParsePlainNumber(t);
  if (!v) doc.Fail(node, std::string(what) + ": expected a number, got '" + node.Scalar() + "'");
  if (!std::isfinite(*v)) doc.Fail(node, std::string(what) + ": expected a finite number");
  return *v;
}

bool GetBool(const Document& doc, const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) doc.Fail(node, std::string(what) + ": expected true or false");
  const std::string t = ToLower(node.Scalar());
  if (t == "true" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "no" || t == "off") return false;
  doc.Fail(node, std::string(what) + ": expected true or false, got '" + node.Scalar() + "'");
}

int GetInt(const Document& doc, const YAML::Node& node, std::string_view what, int lo, int hi) {
  const double v = GetNumber(doc, node, what);
  if (v != std::floor(v) || v < lo || v > hi) {
    doc.Fail(node, std::string(what) + ": expected a whole number from " + std::to_string(lo) +
                       " to " + std::to_string(hi));
  }
  return static_cast<int>(v);
}

std::optional<double> ParseLengthText(std::string_view text, LengthUnit unit, std::string* error) {
  std::string t = ToLower(Trim(text));
  double scale = unit == LengthUnit::kMillimeter ? 1.0 / kMmPerInch : 1.0;
  auto ends_with = [&](std::string_view suffix) {
    return t.size() >= suffix.size() &&
           t.compare(t.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with("mm")) {
    scale = 1.0 / kMmPerInch;
    t = Trim(t.substr(0, t.size() - 2));
  } else if (ends_with("inch")) {
    scale = 1.0;
    t = Trim(t.substr(0, t.size() - 4));
  } else if (ends_with("in")) {
    scale = 1.0;
    t = Trim(t.substr(0, t.size() - 2));
  }
  if (t == "nan" || t == ".nan") {
    *error = "expected a finite length, got NaN";
    return std::nullopt;
  }
  if (t == ".inf" || t == "+.inf" || t == "-.inf" || t == "inf" || t == "-inf") {
    *error = "expected a finite length, got an infinite value";
    return std::nullopt;
  }
  std::optional<double> v = ParsePlainNumber(t);
  if (!v) {
    *error = "expected a length (a number, or a number followed by 'in' or 'mm'), got '" +
             std::string(text) + "'";
    return std::nullopt;
  }
  if (!std::isfinite(*v)) {
    *error = std::string("expected a finite length, got ") + DescribeBad(*v);
    return std::nullopt;
  }
  return *v * scale;
}

std::optional<double> ParseAngleText(std::string_view text, std::string* error) {
  std::string t = ToLower(Trim(text));
  double scale = 1.0;
  auto strip = [&](std::string_view suffix) {
    if (t.size() >= suffix.size() &&
        t.compare(t.size() - suffix.size(), suffix.size(), suffix) == 0) {
      t = Trim(t.substr(0, t.size() - suffix.size()));
      return true;
    }
    return false;
  };
  if (strip("degrees") || strip("degree") || strip("deg")) {
    scale = kPi / 180.0;
  } else if (strip("radians") || strip("radian") || strip("rad")) {
    scale = 1.0;
  }
  const std::string bad =
      "expected an angle (a number of radians, '<n> deg', '<n> rad', or a "
      "multiple of pi such as 'pi/2' or '-3*pi/4'), got '" +
      std::string(text) + "'";
  // Multiples of pi: [sign][k*]pi[/n]
  if (std::size_t at = t.find("pi"); at != std::string::npos) {
    if (scale != 1.0) {
      *error = bad;
      return std::nullopt;
    }
    std::string before = Trim(t.substr(0, at));
    std::string after = Trim(t.substr(at + 2));
    double k = 1.0;
    if (!before.empty()) {
      if (before == "-") {
        k = -1.0;
      } else if (before == "+") {
        k = 1.0;
      } else {
        if (before.back() == '*') before.pop_back();
        std::optional<double> kv = ParsePlainNumber(before);
        if (!kv) {
          *error = bad;
          return std::nullopt;
        }
        k = *kv;
      }
    }
    double n = 1.0;
    if (!after.empty()) {
      if (after[0] != '/') {
        *error = bad;
        return std::nullopt;
      }
      std::optional<double> nv = ParsePlainNumber(after.substr(1));
      if (!nv || *nv == 0) {
        *error = bad;
        return std::nullopt;
      }
      n = *nv;
    }
    const double v = k * kPi / n;
    if (!std::isfinite(v)) {
      *error = bad;
      return std::nullopt;
    }
    return v;
  }
  if (t == "nan" || t == ".nan") {
    *error = "expected a finite angle, got NaN";
    return std::nullopt;
  }
  std::optional<double> v = ParsePlainNumber(t);
  if (!v || !std::isfinite(*v)) {
    *error = bad;
    return std::nullopt;
  }
  return *v * scale;
}

double GetLength(const Document& doc, const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) doc.Fail(node, std::string(what) + ": expected a length");
  std::string error;
  std::optional<double> v = ParseLengthText(node.Scalar(), doc.unit, &error);
  if (!v) doc.Fail(node, std::string(what) + ": " + error);
  // A workcell is a few feet across: a length beyond this is a typo or a unit mix-up, and its
  // volume would overflow the mass (a radius of 1e160 in gave "inf g").
  constexpr double kLongest = 10000;
  if (std::isfinite(*v) && std::abs(*v) > kLongest) {
    doc.Fail(node, std::string(what) + ": " + node.Scalar() +
                       " is beyond any workcell (at most 10000 in in size); check the value and "
                       "its unit");
  }
  return *v;
}

double GetAngle(const Document& doc, const YAML::Node& node, std::string_view what) {
  if (!node.IsScalar()) doc.Fail(node, std::string(what) + ": expected an angle");
  std::string error;
  std::optional<double> v = ParseAngleText(node.Scalar(), &error);
  if (!v) doc.Fail(node, std::string(what) + ": " + error);
  return *v;
}

double GetPositiveLength(const Document& doc, const YAML::Node& node, std::string_view what) {
  const double v = GetLength(doc, node, what);
  if (!(v > 0)) {
    doc.Fail(node, std::string(what) + ": expected a positive length, got " + DescribeBad(v));
  }
  return v;
}

double GetNonNegative(const Document& doc, const YAML::Node& node, std::string_view what) {
  const double v = GetNumber(doc, node, what);
  if (v < 0) doc.Fail(node, std::string(what) + ": expected zero or more, got a negative value");
  return v;
}

namespace {
template <typename Get>
Eigen::Vector3d GetVector(const Document& doc, const YAML::Node& node, std::string_view what,
                          Get get) {
  if (!node.IsSequence() || node.size() != 3) {
    doc.Fail(node, std::string(what) + ": expected a list of three values [x, y, z]");
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<Eigen::Index>(i)] = get(doc, node[i], what);
  }
  return v;
}
}  // namespace

std::string GetMaterial(const Document& doc, const YAML::Node& node, std::string_view what) {
  return ToLower(GetString(doc, node, what));
}

Eigen::Vector3d GetPositiveSize(const Document& doc, const YAML::Node& node,
                                std::string_view what) {
  return GetVector(doc, node, what, GetPositiveLength);
}

Eigen::Vector3d GetLengthVector(const Document& doc, const YAML::Node& node,
                                std::string_view what) {
  return GetVector(doc, node, what, GetLength);
}

// A pose's angle beyond a full turn is almost surely degrees written without `deg` (90 is 5157
// degrees): refused at the value, saying how to write degrees.
static double GetPoseAngle(const Document& doc, const YAML::Node& node, std::string_view what) {
  const double a = GetAngle(doc, node, what);
  if (std::abs(a) > 2 * kPi + 1e-9) {
    doc.Fail(node, fmt::format("{}: {} is more than a full turn ({:.5g} deg: a number without a "
                               "unit is radians); for degrees write '{} deg'",
                               what, node.Scalar(), a * 180 / kPi, node.Scalar()));
  }
  return a;
}

Eigen::Vector3d GetAngleVector(const Document& doc, const YAML::Node& node, std::string_view what) {
  return GetVector(doc, node, what, GetPoseAngle);
}

std::pair<double, double> GetLengthRange(const Document& doc, const YAML::Node& node,
                                         std::string_view what) {
  if (!node.IsSequence() || node.size() != 2) {
    doc.Fail(node, std::string(what) + ": expected a range [min, max]");
  }
  const double lo = GetLength(doc, node[0], what);
  const double hi = GetLength(doc, node[1], what);
  if (lo > hi) doc.Fail(node, std::string(what) + ": min is greater than max");
  return {lo, hi};
}

std::pair<double, double> GetAngleRange(const Document& doc, const YAML::Node& node,
                                        std::string_view what) {
  if (!node.IsSequence() || node.size() != 2) {
    doc.Fail(node, std::string(what) + ": expected a range [min, max]");
  }
  const double lo = GetAngle(doc, node[0], what);
  const double hi = GetAngle(doc, node[1], what);
  if (lo > hi) doc.Fail(node, std::string(what) + ": min is greater than max");
  return {lo, hi};
}

std::vector<sexpr::Node> ReadSexprs(const Document& doc, const YAML::Node& scalar) {
  if (!scalar.IsScalar()) doc.Fail(scalar, "expected S-expression text");
  sexpr::TextOrigin origin;
  origin.file = doc.path;
  const YAML::Mark mark = scalar.Mark();
  origin.first_line = mark.line + 1;
  origin.first_col = mark.column + 1;
  // Find the indicator in the raw text to map the scalar's content back to file positions.
  std::vector<std::string_view> lines;
  {
    std::string_view all(doc.text);
    std::size_t start = 0;
    while (start <= all.size()) {
      std::size_t nl = all.find('\n', start);
      if (nl == std::string_view::npos) nl = all.size();
      lines.push_back(all.substr(start, nl - start));
      start = nl + 1;
    }
  }
  char indicator = 0;
  if (mark.line >= 0 && static_cast<std::size_t>(mark.line) < lines.size()) {
    std::string_view line = lines[static_cast<std::size_t>(mark.line)];
    if (static_cast<std::size_t>(mark.column) < line.size()) {
      indicator = line[static_cast<std::size_t>(mark.column)];
    }
  }
  if (indicator == '|' || indicator == '>') {
    // Block scalar: content starts on the next line, indented.
    origin.first_line = mark.line + 2;
    int indent = -1;
    for (std::size_t l = static_cast<std::size_t>(mark.line) + 1; l < lines.size(); ++l) {
      std::string_view line = lines[l];
      std::size_t n = 0;
      while (n < line.size() && line[n] == ' ') ++n;
      if (n == line.size()) {
        origin.line_start_cols.push_back(indent < 0 ? 1 : indent + 1);
        continue;
      }
      if (indent < 0) indent = static_cast<int>(n);
      origin.line_start_cols.push_back(indent + 1);
    }
    origin.first_col = indent < 0 ? 1 : indent + 1;
  } else if (indicator == '"' || indicator == '\'') {
    origin.first_col = mark.column + 2;
  }
  return sexpr::ReadAll(scalar.Scalar(), origin);
}

sexpr::Node ReadSexpr(const Document& doc, const YAML::Node& scalar) {
  std::vector<sexpr::Node> forms = ReadSexprs(doc, scalar);
  if (forms.empty()) doc.Fail(scalar, "expected an S-expression, found nothing");
  if (forms.size() > 1) {
    throw InputError(forms[1].loc, "expected one S-expression; found more after the first");
  }
  return std::move(forms[0]);
}

}  // namespace lama::yaml
