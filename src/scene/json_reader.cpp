#include "fieldray/scene/json_reader.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fieldray/util/error.h"

namespace fieldray {

JsonNode::JsonNode(const nlohmann::json& value, std::string path, std::string file)
    : value_(&value), path_(std::move(path)), file_(std::move(file)) {}

void JsonNode::fail(const std::string& message) const { throw InputError(file_, path_, message); }

double JsonNode::number() const {
  if (!value_->is_number()) fail("expected a number, got " + value_->dump());
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

double JsonNode::number(double lo, double hi) const {
  const double v = number();
  if (v < lo || v > hi) {
    fail("must lie in [" + nlohmann::json(lo).dump() + ", " + nlohmann::json(hi).dump() +
         "], got " + value_->dump());
  }
  return v;
}

double JsonNode::positive() const {
  const double v = number();
  if (!(v > 0)) fail("must be > 0, got " + value_->dump());
  return v;
}

long long JsonNode::integer(long long lo, long long hi) const {
  if (!value_->is_number_integer() &&
      !(value_->is_number_float() && std::floor(value_->get<double>()) == value_->get<double>()))
    fail("expected an integer, got " + value_->dump());
  const double v = value_->get<double>();
  if (v < double(lo) || v > double(hi)) {
    fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         value_->dump());
  }
  return static_cast<long long>(v);
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + value_->dump());
  return value_->get<bool>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail("expected a string, got " + value_->dump());
  return value_->get<std::string>();
}

std::string JsonNode::choice(const std::vector<std::string>& choices) const {
  const std::string s = string();
  for (const auto& c : choices)
    if (s == c) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + ("\"" + c + "\"");
  fail("expected one of " + list + ", got \"" + s + "\"");
}

std::vector<double> JsonNode::numbers(std::size_t count) const {
  if (!value_->is_array() || value_->size() != count)
    fail("expected an array of " + std::to_string(count) + " numbers, got " + value_->dump());
  std::vector<double> out;
  for (const JsonNode& item : items()) out.push_back(item.number());
  return out;
}

openvdb::math::Vec3d JsonNode::vec3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

openvdb::math::Vec3d JsonNode::unitVec3() const {
  openvdb::math::Vec3d v = vec3();
  const double largest = std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  if (!(largest > 0)) fail("must not be the zero vector");
  // |v| overflows for a component above ~1.3e154 (and the unit vector would be 0): scale the
  // largest component to 1 first. Vectors with components within [1e-150, 1e150] are
  // normalised as before, to the bit.
  if (largest > 1e150 || largest < 1e-150) v /= largest;
  v.normalize();
  return v;
}

std::vector<JsonNode> JsonNode::items() const {
  if (!value_->is_array()) fail("expected an array, got " + value_->dump());
  std::vector<JsonNode> out;
  for (std::size_t i = 0; i < value_->size(); ++i)
    out.emplace_back((*value_)[i], path_ + "[" + std::to_string(i) + "]", file_);
  return out;
}

ObjectReader::ObjectReader(const JsonNode& node) : node_(node) {
  if (!node.isObject()) node.fail("expected an object, got " + node.json().dump());
}

bool ObjectReader::has(const std::string& key) const { return node_.json().contains(key); }

std::optional<JsonNode> ObjectReader::get(const std::string& key) {
  used_.insert(key);
  auto it = node_.json().find(key);
  if (it == node_.json().end() || it->is_null()) return std::nullopt;
  return JsonNode(*it, node_.path().empty() ? key : node_.path() + "." + key, node_.file());
}

JsonNode ObjectReader::require(const std::string& key) {
  auto v = get(key);
  if (!v) node_.fail("missing required key \"" + key + "\"");
  return *v;
}

namespace {

/// Edit distance with adjacent transpositions (optimal string alignment): `tua` is one edit
/// from `tau`. Keys are short; no Debian library offers it for C++.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1] ? 1 : 0)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

void ObjectReader::finish() const {
  for (auto it = node_.json().begin(); it != node_.json().end(); ++it) {
    if (used_.count(it.key())) continue;
    const std::string path = node_.path().empty() ? it.key() : node_.path() + "." + it.key();
    // The nearest key this block knows, when it is a likely typo (`tua` for `tau`).
    std::string nearest;
    std::size_t best = std::max<std::size_t>(1, it.key().size() / 3) + 1;
    for (const std::string& known : used_)
      if (const std::size_t d = editDistance(it.key(), known); d < best) best = d, nearest = known;
    throw InputError(
        node_.file(), path,
        nearest.empty() ? "unknown key" : "unknown key (did you mean \"" + nearest + "\"?)");
  }
}

}  // namespace fieldray
