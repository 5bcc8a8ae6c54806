#include "llama_runtime/value.h"

#include <fmt/format.h>

#include "llama_runtime/reff.h"

namespace lama::llama {

const char* ToString(ValueKind kind) {
  switch (kind) {
    case ValueKind::kNil:
      return "NIL";
    case ValueKind::kTrue:
      return "T";
    case ValueKind::kNumber:
      return "a number";
    case ValueKind::kString:
      return "a string";
    case ValueKind::kSymbol:
      return "a symbol";
    case ValueKind::kList:
      return "a list";
    case ValueKind::kReff:
      return "a reff";
  }
  return "?";
}

Value Value::String(std::string s) {
  Value v;
  v.kind = ValueKind::kString;
  v.text = std::make_shared<const TextObject>(TextObject{std::move(s)});
  return v;
}

Value Value::Symbol(std::string upper_name) {
  Value v;
  v.kind = ValueKind::kSymbol;
  v.text = std::make_shared<const TextObject>(TextObject{std::move(upper_name)});
  return v;
}

Value Value::List(std::vector<Value> items, VectorUnit unit) {
  if (items.empty()) return Nil();  // () is NIL, as in every Lisp
  Value v;
  v.kind = ValueKind::kList;
  v.unit = unit;
  v.list = std::make_shared<const ListObject>(ListObject{std::move(items)});
  return v;
}

Value Value::OfReff(std::shared_ptr<Reff> r) {
  Value v;
  v.kind = ValueKind::kReff;
  v.reff = std::move(r);
  return v;
}

const std::string& Value::str() const {
  static const std::string kEmpty;
  return text ? text->text : kEmpty;
}

const std::vector<Value>& Value::items() const {
  static const std::vector<Value> kEmpty;
  return list ? list->items : kEmpty;
}

std::string Value::ToString() const {
  switch (kind) {
    case ValueKind::kNil:
      return "NIL";
    case ValueKind::kTrue:
      return "T";
    case ValueKind::kNumber:
      return fmt::format("{:.10g}", number + 0.0);
    case ValueKind::kString: {
      std::string out = "\"";
      for (char c : str()) {
        if (c == '"' || c == '\\') out.push_back('\\');
        out.push_back(c);
      }
      return out + "\"";
    }
    case ValueKind::kSymbol:
      return str();
    case ValueKind::kList: {
      std::string out = "(";
      for (std::size_t i = 0; i < items().size(); ++i) {
        if (i > 0) out.push_back(' ');
        out += items()[i].ToString();
      }
      return out + ")";
    }
    case ValueKind::kReff:
      return reff ? "#<REFF " + reff->name + ">" : "#<REFF>";
  }
  return "?";
}

bool Eq(const Value& a, const Value& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case ValueKind::kNil:
    case ValueKind::kTrue:
      return true;
    case ValueKind::kNumber:
      return a.number == b.number;
    case ValueKind::kString:
    case ValueKind::kSymbol:
      return a.str() == b.str();
    case ValueKind::kList:
      return a.list == b.list;
    case ValueKind::kReff:
      return a.reff == b.reff;
  }
  return false;
}

}  // namespace lama::llama
