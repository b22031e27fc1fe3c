#include "engine/core/json_file.h"

#include <cmath>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace panopose {
namespace {

std::string EscapePointerToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

}  // namespace

Json ParseJsonText(const std::string& text, const std::string& source_name) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // Translate the byte offset into line and column.
    size_t byte = std::min<size_t>(e.byte, text.size());
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    // nlohmann prefixes "[json.exception.parse_error.101] parse error at line x, column y: "
    const auto colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw Error(source_name + ": line " + std::to_string(line) + ", column " +
                std::to_string(col) + ": invalid JSON (" + what + ")");
  }
}

Json ReadJsonFile(const std::filesystem::path& file) {
  return ParseJsonText(ReadFileToString(file), file.string());
}

std::string JsonTypeName(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "object";
    case Json::value_t::array: return "array";
    case Json::value_t::string: return "string";
    case Json::value_t::boolean: return "boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned: return "integer";
    case Json::value_t::number_float: return "number";
    default: return "value";
  }
}

JsonCursor::JsonCursor(const Json& node, std::string source, std::string pointer)
    : node_(&node), source_(std::move(source)), pointer_(std::move(pointer)) {}

void JsonCursor::Fail(const std::string& problem) const {
  throw Error(source_ + ": " + (pointer_.empty() ? "/" : pointer_) + ": " + problem);
}

void JsonCursor::RequireObject() const {
  if (!node_->is_object()) Fail("expected an object, got " + JsonTypeName(*node_));
}
void JsonCursor::RequireArray() const {
  if (!node_->is_array()) Fail("expected an array, got " + JsonTypeName(*node_));
}

bool JsonCursor::Has(const std::string& key) const {
  return node_->is_object() && node_->contains(key);
}

JsonCursor JsonCursor::operator[](const std::string& key) const {
  RequireObject();
  auto it = node_->find(key);
  if (it == node_->end()) Fail("missing required member \"" + key + "\"");
  return JsonCursor(*it, source_, pointer_ + "/" + EscapePointerToken(key));
}

JsonCursor JsonCursor::At(size_t index) const {
  RequireArray();
  if (index >= node_->size())
    Fail("index " + std::to_string(index) + " out of range (size " +
         std::to_string(node_->size()) + ")");
  return JsonCursor((*node_)[index], source_, pointer_ + "/" + std::to_string(index));
}

size_t JsonCursor::Size() const {
  RequireArray();
  return node_->size();
}

double JsonCursor::AsDouble() const {
  if (!node_->is_number()) Fail("expected a number, got " + JsonTypeName(*node_));
  const double v = node_->get<double>();
  if (!std::isfinite(v)) Fail("expected a finite number");
  return v;
}

int JsonCursor::AsInt() const {
  if (node_->is_number_integer()) {
    const auto v = node_->get<long long>();
    if (v < INT32_MIN || v > INT32_MAX) Fail("integer out of range");
    return static_cast<int>(v);
  }
  if (node_->is_number_float()) {
    const double v = node_->get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 2e9) return static_cast<int>(v);
    Fail("expected an integer, got " + node_->dump());
  }
  Fail("expected an integer, got " + JsonTypeName(*node_));
}

bool JsonCursor::AsBool() const {
  if (!node_->is_boolean()) Fail("expected true or false, got " + JsonTypeName(*node_));
  return node_->get<bool>();
}

std::string JsonCursor::AsString() const {
  if (!node_->is_string()) Fail("expected a string, got " + JsonTypeName(*node_));
  return node_->get<std::string>();
}

std::vector<double> JsonCursor::AsDoubles() const {
  RequireArray();
  std::vector<double> out;
  out.reserve(node_->size());
  for (size_t i = 0; i < node_->size(); ++i) out.push_back(At(i).AsDouble());
  return out;
}

double JsonCursor::GetDouble(const std::string& key, double fallback) const {
  return Has(key) ? (*this)[key].AsDouble() : fallback;
}
int JsonCursor::GetInt(const std::string& key, int fallback) const {
  return Has(key) ? (*this)[key].AsInt() : fallback;
}
bool JsonCursor::GetBool(const std::string& key, bool fallback) const {
  return Has(key) ? (*this)[key].AsBool() : fallback;
}
std::string JsonCursor::GetString(const std::string& key, const std::string& fallback) const {
  return Has(key) ? (*this)[key].AsString() : fallback;
}

void JsonCursor::CheckKnownKeys(std::initializer_list<const char*> known) const {
  RequireObject();
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      Fail("unknown member \"" + it.key() + "\" (expected one of: " + list + ")");
    }
  }
}

}  // namespace panopose
