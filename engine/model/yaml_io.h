#pragma once
// Reading LAMA's YAML files with located errors.
//
// Every error names the file, line and column (1-based) of the offending node and says what was
// expected; a missing key is reported at its parent mapping. Files are read whole and checked
// before yaml-cpp builds its tree: at most 16 MiB, and anchors/aliases may not expand the document
// beyond 1e6 nodes (a "billion laughs" alias bomb is refused in time proportional to the file's
// size), and a mapping may not hold a key twice (yaml-cpp would keep one value and drop the other
// silently). yaml-cpp itself bounds the nesting depth.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/error.h"
#include "engine/common/source_location.h"
#include "llama_runtime/reader/sexpr.h"

namespace lama::yaml {

enum class LengthUnit { kInch, kMillimeter };

struct LoadLimits {
  std::size_t max_bytes = 16u << 20;
  std::size_t max_expanded_nodes = 1'000'000;
};

// A parsed YAML file: its root node, raw text (for locating text embedded in block scalars) and
// the unit bare lengths are in.
struct Document {
  std::string path;           // as given (used in messages)
  std::filesystem::path dir;  // directory of the file, for relative references
  std::string text;
  YAML::Node root;
  LengthUnit unit = LengthUnit::kInch;

  // Location of a node (1-based); `node` may be invalid, then `fallback` is used.
  SourceLocation Where(const YAML::Node& node) const;
  SourceLocation Where(const YAML::Node& node, const YAML::Node& fallback) const;
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& message) const;

  // Resolves a path written in this file relative to the file's directory.
  std::filesystem::path Resolve(const std::string& relative) const;
};

// Reads and parses `path`. Throws InputError (missing file, syntax error, alias bomb, ...).
Document LoadFile(const std::string& path, const LoadLimits& limits = {});
// Same for text held in memory (tests); `name` is used in messages.
Document LoadText(const std::string& text, const std::string& name,
                  const std::filesystem::path& dir = ".", const LoadLimits& limits = {});

// --- Typed access; every function throws InputError at the node's location. ---

// Requires `node` to be a map whose keys are all in `allowed`.
void CheckKeys(const Document& doc, const YAML::Node& node, std::string_view what,
               std::initializer_list<std::string_view> allowed);
// The value under `key`; throws "missing key" at `map` when absent.
YAML::Node Required(const Document& doc, const YAML::Node& map, std::string_view key,
                    std::string_view what);
// The value under `key` or an invalid node.
YAML::Node Optional(const YAML::Node& map, std::string_view key);

std::string GetString(const Document& doc, const YAML::Node& node, std::string_view what);
// A name: a non-empty scalar without spaces or parentheses, upper-cased (names are
// case-insensitive, like the thesis's symbols).
std::string GetName(const Document& doc, const YAML::Node& node, std::string_view what);
double GetNumber(const Document& doc, const YAML::Node& node, std::string_view what);
bool GetBool(const Document& doc, const YAML::Node& node, std::string_view what);
int GetInt(const Document& doc, const YAML::Node& node, std::string_view what, int lo, int hi);
// A length: a number in the file's unit, or "<number> in" / "<number> mm". In inches.
double GetLength(const Document& doc, const YAML::Node& node, std::string_view what);
// An angle: a number in radians, "<number> deg", "<number> rad", "pi", "pi/2", "-pi/4",
// "3*pi/2" (optionally followed by "rad"). In radians.
double GetAngle(const Document& doc, const YAML::Node& node, std::string_view what);
// A positive finite length / number (zero, negative, NaN refused with the value named).
double GetPositiveLength(const Document& doc, const YAML::Node& node, std::string_view what);
double GetNonNegative(const Document& doc, const YAML::Node& node, std::string_view what);
Eigen::Vector3d GetLengthVector(const Document& doc, const YAML::Node& node, std::string_view what);
// [x, y, z] of positive finite lengths (box sizes).
Eigen::Vector3d GetPositiveSize(const Document& doc, const YAML::Node& node, std::string_view what);
// A material name (lower-cased; materials are case-insensitive).
std::string GetMaterial(const Document& doc, const YAML::Node& node, std::string_view what);
Eigen::Vector3d GetAngleVector(const Document& doc, const YAML::Node& node, std::string_view what);
// [lo, hi] with lo <= hi, in inches or radians.
std::pair<double, double> GetLengthRange(const Document& doc, const YAML::Node& node,
                                         std::string_view what);
std::pair<double, double> GetAngleRange(const Document& doc, const YAML::Node& node,
                                        std::string_view what);

// Reads S-expressions from a string scalar, with locations mapped into this YAML file.
std::vector<sexpr::Node> ReadSexprs(const Document& doc, const YAML::Node& scalar);
sexpr::Node ReadSexpr(const Document& doc, const YAML::Node& scalar);

// Parses a length or angle written as text (shared with the CLI's --constraint and --param).
std::optional<double> ParseLengthText(std::string_view text, LengthUnit unit, std::string* error);
std::optional<double> ParseAngleText(std::string_view text, std::string* error);

}  // namespace lama::yaml
