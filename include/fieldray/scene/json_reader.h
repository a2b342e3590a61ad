// Typed, path-aware reading of JSON scene values (Mitsuba's "unused keys are reported"):
// every value knows its dotted path, every error names it, and an object reader refuses the
// keys nobody asked for.
#pragma once

#include <openvdb/math/Vec3.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace fieldray {

/// One JSON value with the dotted path that reached it and the file it came from.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string path, std::string file);

  [[noreturn]] void fail(const std::string& message) const;

  const nlohmann::json& json() const { return *value_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }

  bool isString() const { return value_->is_string(); }
  bool isNumber() const { return value_->is_number(); }
  bool isObject() const { return value_->is_object(); }
  bool isArray() const { return value_->is_array(); }

  double number() const;
  /// A finite number in [lo, hi].
  double number(double lo, double hi) const;
  /// A number > 0 (and finite).
  double positive() const;
  long long integer(long long lo, long long hi) const;
  bool boolean() const;
  std::string string() const;
  /// One of `choices`; the error lists them.
  std::string choice(const std::vector<std::string>& choices) const;
  openvdb::math::Vec3d vec3() const;
  /// A non-zero [x, y, z], normalised (directions, normals, axes).
  openvdb::math::Vec3d unitVec3() const;
  std::vector<double> numbers(std::size_t count) const;
  std::vector<JsonNode> items() const;

 private:
  const nlohmann::json* value_;
  std::string path_, file_;
};

/// Reads the keys of one JSON object; finish() fails on any key that was never asked for.
class ObjectReader {
 public:
  explicit ObjectReader(const JsonNode& node);

  std::optional<JsonNode> get(const std::string& key);
  JsonNode require(const std::string& key);
  bool has(const std::string& key) const;
  const JsonNode& node() const { return node_; }
  /// Throws InputError naming the first unknown key.
  void finish() const;

 private:
  JsonNode node_;
  std::set<std::string> used_;
};

}  // namespace fieldray
