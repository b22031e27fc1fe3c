// Reading JSON documents with errors a user can act on: every failure names the
// file, the JSON path (RFC 6901 pointer, e.g. /settings/fit/s) and the problem.
#pragma once

#include <array>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace panopose {

using Json = nlohmann::json;

// Parses a whole file. Throws Error("<file>: line L, column C: <what>") on a
// syntax error (including a truncated file) and Error("<file>: cannot open ...")
// when it cannot be read.
Json ReadJsonFile(const std::filesystem::path& file);
// Parses text that came from `source_name` (used in messages only).
Json ParseJsonText(const std::string& text, const std::string& source_name);

// A read-only view of one node of a parsed document that remembers where it is.
class JsonCursor {
 public:
  JsonCursor(const Json& node, std::string source, std::string pointer = "");

  const Json& raw() const { return *node_; }
  const std::string& source() const { return source_; }
  // "" for the root; "/a/0/b" below it.
  const std::string& pointer() const { return pointer_; }

  bool IsObject() const { return node_->is_object(); }
  bool IsArray() const { return node_->is_array(); }
  bool Has(const std::string& key) const;

  // Child of an object; throws when the node is not an object or the key is missing.
  JsonCursor operator[](const std::string& key) const;
  // Element of an array; throws when out of range.
  JsonCursor At(size_t index) const;
  // Number of elements of an array (throws when not an array).
  size_t Size() const;

  // Typed values. Integers must be integral; doubles accept any number.
  double AsDouble() const;
  int AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubles() const;
  template <size_t N>
  std::array<double, N> AsFixed() const {
    std::vector<double> v = AsDoubles();
    if (v.size() != N) Fail("expected an array of " + std::to_string(N) + " numbers, got " +
                            std::to_string(v.size()));
    std::array<double, N> a{};
    for (size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
  }

  // Convenience: optional members with defaults (the member must have the right
  // type when present).
  double GetDouble(const std::string& key, double fallback) const;
  int GetInt(const std::string& key, int fallback) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;

  // Throws naming the first member not in `known` (catches typos in settings).
  void CheckKnownKeys(std::initializer_list<const char*> known) const;
  void RequireObject() const;
  void RequireArray() const;

  [[noreturn]] void Fail(const std::string& problem) const;

 private:
  const Json* node_;
  std::string source_;
  std::string pointer_;
};

// Human name of a JSON value's type ("number", "string", ...).
std::string JsonTypeName(const Json& j);

}  // namespace panopose
