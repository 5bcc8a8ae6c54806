#pragma once
// Values of the LLAMA interpreter (thesis Appendix 1: "LLAMA merely extends LISP").
//
// A Value is NIL, T, a number (inches, radians, newtons: whatever the program computes), a string
// (only as an ERROR message or quoted data; string literals elsewhere are parameter names, see
// parameters.h), a symbol (quoted data, or the termination a motion returns: POSITION, FORCE,
// TIME), a list (a vector of numbers built by INCH, DEGREE, LIST, ... or quoted data), or a reff (a
// reference frame, reff.h). Numbers are stored inline; the other kinds share an immutable heap
// object, except reffs, which ATTACH re-links in place (they are reference objects, as in the
// thesis's "(ATTACH F1 ARM)" where F1 keeps following the arm).

#include <memory>
#include <string>
#include <vector>

namespace lama::llama {

struct Reff;

enum class ValueKind : unsigned char { kNil, kTrue, kNumber, kString, kSymbol, kList, kReff };

// What a list of numbers measures, from the unit form that built it (REF tells its displacement
// list from its angle list by this when both are written with units).
enum class VectorUnit : unsigned char { kNone, kLength, kAngle };

const char* ToString(ValueKind kind);  // "NIL", "T", "number", ...

struct Value;

struct TextObject {
  std::string text;
};

struct ListObject {
  std::vector<Value> items;
};

struct Value {
  ValueKind kind = ValueKind::kNil;
  VectorUnit unit = VectorUnit::kNone;  // lists only
  double number = 0.0;                  // kNumber
  std::shared_ptr<const TextObject> text;
  std::shared_ptr<const ListObject> list;
  std::shared_ptr<Reff> reff;

  static Value Nil() { return Value(); }
  static Value True() {
    Value v;
    v.kind = ValueKind::kTrue;
    return v;
  }
  static Value Bool(bool b) { return b ? True() : Nil(); }
  static Value Number(double x) {
    Value v;
    v.kind = ValueKind::kNumber;
    v.number = x;
    return v;
  }
  static Value String(std::string s);
  static Value Symbol(std::string upper_name);
  static Value List(std::vector<Value> items, VectorUnit unit = VectorUnit::kNone);
  static Value OfReff(std::shared_ptr<Reff> r);

  bool truthy() const { return kind != ValueKind::kNil; }
  bool is_number() const { return kind == ValueKind::kNumber; }
  const std::string& str() const;           // kString, kSymbol
  const std::vector<Value>& items() const;  // kList (empty for NIL)

  // Lisp printing: numbers with up to 10 significant digits, strings quoted.
  std::string ToString() const;
};

// EQ: numbers by value, symbols by name, reffs by identity, NIL and T by kind.
bool Eq(const Value& a, const Value& b);

}  // namespace lama::llama
