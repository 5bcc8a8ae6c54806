#include "llama_runtime/builtins.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace lama::llama {
namespace {

Value Finite(double x, const char* name) {
  if (!std::isfinite(x)) throw Fault(std::string(name) + " gave a result that is not finite");
  return Value::Number(x);
}

Value Add(const Value* a, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += ExpectNumber(a[i], "an argument of +");
  return Finite(s, "+");
}

Value Subtract(const Value* a, int n) {
  double s = ExpectNumber(a[0], "an argument of -");
  if (n == 1) return Value::Number(-s);
  for (int i = 1; i < n; ++i) s -= ExpectNumber(a[i], "an argument of -");
  return Finite(s, "-");
}

Value Multiply(const Value* a, int n) {
  double s = 1.0;
  for (int i = 0; i < n; ++i) s *= ExpectNumber(a[i], "an argument of *");
  return Finite(s, "*");
}

Value Divide(const Value* a, int n) {
  double s = ExpectNumber(a[0], "an argument of /");
  if (n == 1) {
    if (s == 0.0) throw Fault("division by zero");
    return Value::Number(1.0 / s);
  }
  for (int i = 1; i < n; ++i) {
    const double d = ExpectNumber(a[i], "an argument of /");
    if (d == 0.0) throw Fault("division by zero");
    s /= d;
  }
  return Finite(s, "/");
}

Value Abs(const Value* a, int) {
  return Value::Number(std::abs(ExpectNumber(a[0], "ABS's argument")));
}

Value Min(const Value* a, int n) {
  double m = ExpectNumber(a[0], "an argument of MIN");
  for (int i = 1; i < n; ++i) m = std::min(m, ExpectNumber(a[i], "an argument of MIN"));
  return Value::Number(m);
}

Value Max(const Value* a, int n) {
  double m = ExpectNumber(a[0], "an argument of MAX");
  for (int i = 1; i < n; ++i) m = std::max(m, ExpectNumber(a[i], "an argument of MAX"));
  return Value::Number(m);
}

Value Sqrt(const Value* a, int) {
  const double x = ExpectNumber(a[0], "SQRT's argument");
  if (x < 0) throw Fault("SQRT of a negative number");
  return Value::Number(std::sqrt(x));
}

Value Sin(const Value* a, int) {
  return Value::Number(std::sin(ExpectNumber(a[0], "SIN's argument")));
}
Value Cos(const Value* a, int) {
  return Value::Number(std::cos(ExpectNumber(a[0], "COS's argument")));
}
// (ATAN y) or Maclisp's (ATAN y x): the angle of (x, y), in (-pi, pi].
Value Atan(const Value* a, int n) {
  const double y = ExpectNumber(a[0], "ATAN's argument");
  if (n == 1) return Value::Number(std::atan(y));
  return Value::Number(std::atan2(y, ExpectNumber(a[1], "ATAN's argument")));
}

template <typename Cmp>
Value Compare(const Value* a, int n, const char* what) {
  for (int i = 0; i + 1 < n; ++i) {
    if (!Cmp()(ExpectNumber(a[i], what), ExpectNumber(a[i + 1], what))) return Value::Nil();
  }
  return Value::True();
}

Value Less(const Value* a, int n) { return Compare<std::less<double>>(a, n, "an argument of <"); }
Value Greater(const Value* a, int n) {
  return Compare<std::greater<double>>(a, n, "an argument of >");
}
Value NumEqual(const Value* a, int n) {
  return Compare<std::equal_to<double>>(a, n, "an argument of =");
}
Value LessEq(const Value* a, int n) {
  return Compare<std::less_equal<double>>(a, n, "an argument of <=");
}
Value GreaterEq(const Value* a, int n) {
  return Compare<std::greater_equal<double>>(a, n, "an argument of >=");
}

Value Not(const Value* a, int) { return Value::Bool(!a[0].truthy()); }
Value EqFn(const Value* a, int) { return Value::Bool(Eq(a[0], a[1])); }
Value ListFn(const Value* a, int n) { return Value::List(std::vector<Value>(a, a + n)); }

constexpr Builtin kBuiltins[] = {
    {"+", 0, -1, true, Type::kNumber, Add},      {"+$", 0, -1, true, Type::kNumber, Add},
    {"-", 1, -1, true, Type::kNumber, Subtract}, {"-$", 1, -1, true, Type::kNumber, Subtract},
    {"*", 0, -1, true, Type::kNumber, Multiply}, {"*$", 0, -1, true, Type::kNumber, Multiply},
    {"/", 1, -1, true, Type::kNumber, Divide},   {"//$", 1, -1, true, Type::kNumber, Divide},
    {"ABS", 1, 1, true, Type::kNumber, Abs},     {"MIN", 1, -1, true, Type::kNumber, Min},
    {"MAX", 1, -1, true, Type::kNumber, Max},    {"SQRT", 1, 1, true, Type::kNumber, Sqrt},
    {"SIN", 1, 1, true, Type::kNumber, Sin},     {"COS", 1, 1, true, Type::kNumber, Cos},
    {"ATAN", 1, 2, true, Type::kNumber, Atan},   {"<", 2, -1, true, Type::kBool, Less},
    {">", 2, -1, true, Type::kBool, Greater},    {"=", 2, -1, true, Type::kBool, NumEqual},
    {"<=", 2, -1, true, Type::kBool, LessEq},    {">=", 2, -1, true, Type::kBool, GreaterEq},
    {"LESSP", 2, -1, true, Type::kBool, Less},   {"GREATERP", 2, -1, true, Type::kBool, Greater},
    {"NOT", 1, 1, false, Type::kBool, Not},      {"NULL", 1, 1, false, Type::kBool, Not},
    {"EQ", 2, 2, false, Type::kBool, EqFn},      {"LIST", 0, -1, false, Type::kList, ListFn},
};

}  // namespace

const char* ToString(Type t) {
  switch (t) {
    case Type::kAny:
      return "anything";
    case Type::kNumber:
      return "a number";
    case Type::kBool:
      return "T or NIL";
    case Type::kReff:
      return "a reff";
    case Type::kList:
      return "a list";
    case Type::kSymbol:
      return "a symbol";
    case Type::kString:
      return "a string";
  }
  return "?";
}

double ExpectNumber(const Value& v, const char* what) {
  if (v.kind != ValueKind::kNumber) {
    throw Fault(std::string(what) + " must be a number, got " + ToString(v.kind) + " (" +
                v.ToString() + ")");
  }
  return v.number;
}

const Builtin* FindBuiltin(std::string_view upper_name) {
  for (const Builtin& b : kBuiltins) {
    if (upper_name == b.name) return &b;
  }
  return nullptr;
}

int BuiltinIndex(const Builtin& b) { return static_cast<int>(&b - kBuiltins); }

const Builtin& BuiltinAt(int index) { return kBuiltins[index]; }

std::vector<std::string_view> BuiltinNames() {
  std::vector<std::string_view> out;
  for (const Builtin& b : kBuiltins) out.emplace_back(b.name);
  return out;
}

}  // namespace lama::llama
