#include "recipe_yaml.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "ttool/core/error.hpp"

namespace ttool::render::recipe_yaml {

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

namespace {

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// Replaces every ${VAR}; nullopt when a variable is unset.
std::optional<std::string> expand_variables(const std::string& text, const std::string& where_for_errors) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "${") == 0) {
      const std::size_t end = text.find('}', i + 2);
      if (end == std::string::npos) throw Error(where_for_errors + ": '${' has no closing '}'; write ${NAME}.");
      const std::string name = text.substr(i + 2, end - i - 2);
      const char* value = std::getenv(name.c_str());
      if (value == nullptr || *value == '\0') return std::nullopt;
      out += value;
      i = end + 1;
    } else {
      out += text[i++];
    }
  }
  return out;
}

}  // namespace

MapReader::MapReader(const YAML::Node& node, std::filesystem::path file, std::string key_path)
    : node_(node), file_(std::move(file)), key_path_(std::move(key_path)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw Error(fmt::format("{}:{}: key '{}' must be a map of settings; write `{}:` followed by indented `key: value` lines.",
                            file_.string(), line_of(node_), key_path_.empty() ? "(top level)" : key_path_,
                            key_path_.empty() ? "kind" : key_path_));
  }
}

bool MapReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node MapReader::node(const std::string& key) {
  used_.insert(key);
  if (!node_ || !node_.IsMap()) return YAML::Node();
  return node_[key];
}

MapReader MapReader::map(const std::string& key) { return MapReader(node(key), file_, full_key(key)); }

void MapReader::fail_at(const YAML::Node& where, const std::string& key, const std::string& problem) const {
  const int line = line_of(where) > 0 ? line_of(where) : line_of(node_);
  throw Error(fmt::format("{}:{}: key '{}': {}.", file_.string(), line, full_key(key), problem));
}

void MapReader::fail(const std::string& key, const std::string& problem) const {
  YAML::Node value = node_ && node_.IsMap() ? node_[key] : YAML::Node();
  fail_at(value, key, problem);
}

double MapReader::number(const std::string& key, double fallback, double min, double max) {
  const YAML::Node value = node(key);
  if (!value || value.IsNull()) return fallback;
  double x = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, x) || !std::isfinite(x)) {
    fail_at(value, key, fmt::format("expected a number, got '{}'; write e.g. {}", value.IsScalar() ? value.Scalar() : "a list or map", fallback));
  }
  if (x < min || x > max) fail_at(value, key, fmt::format("{} is outside [{}, {}]; pick a value in that range", x, min, max));
  return x;
}

int MapReader::integer(const std::string& key, int fallback, int min, int max) {
  const YAML::Node value = node(key);
  if (!value || value.IsNull()) return fallback;
  long long x = 0;
  if (!value.IsScalar() || !YAML::convert<long long>::decode(value, x)) {
    fail_at(value, key, fmt::format("expected a whole number, got '{}'; write e.g. {}", value.IsScalar() ? value.Scalar() : "a list or map", fallback));
  }
  if (x < min || x > max) fail_at(value, key, fmt::format("{} is outside [{}, {}]; pick a value in that range", x, min, max));
  return static_cast<int>(x);
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  const YAML::Node value = node(key);
  if (!value || value.IsNull()) return fallback;
  bool b = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, b)) {
    fail_at(value, key, fmt::format("expected true or false, got '{}'", value.IsScalar() ? value.Scalar() : "a list or map"));
  }
  return b;
}

std::string MapReader::text(const std::string& key, const std::string& fallback) {
  const YAML::Node value = node(key);
  if (!value || value.IsNull()) return fallback;
  if (!value.IsScalar()) fail_at(value, key, "expected a single value, got a list or map; write `key: value`");
  return value.Scalar();
}

std::string MapReader::choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices) {
  const std::string value = text(key, fallback);
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  fail(key, fmt::format("'{}' is not one of {}; pick one of them", value, join(choices)));
}

Range MapReader::range(const std::string& key, const Range& fallback, double lo, double hi) {
  const YAML::Node value = node(key);
  if (!value || value.IsNull()) return fallback;
  Range r;
  bool ok = false;
  if (value.IsScalar()) {
    ok = YAML::convert<double>::decode(value, r.min);
    r.max = r.min;
  } else if (value.IsSequence() && value.size() == 2) {
    ok = YAML::convert<double>::decode(value[0], r.min) && YAML::convert<double>::decode(value[1], r.max);
  }
  if (!ok || !std::isfinite(r.min) || !std::isfinite(r.max) || r.min > r.max) {
    fail_at(value, key, fmt::format("expected [min, max] with min <= max (or one number), e.g. [{}, {}]", fallback.min, fallback.max));
  }
  if (r.min < lo || r.max > hi) fail_at(value, key, fmt::format("[{}, {}] is not within [{}, {}]; narrow it", r.min, r.max, lo, hi));
  return r;
}

std::vector<double> MapReader::numbers(const std::string& key, std::size_t count) {
  const YAML::Node value = node(key);
  std::vector<double> out;
  bool ok = value && value.IsSequence() && value.size() == count;
  for (std::size_t i = 0; ok && i < count; ++i) {
    double x = 0.0;
    ok = YAML::convert<double>::decode(value[i], x) && std::isfinite(x);
    out.push_back(x);
  }
  if (!ok) fail_at(value, key, fmt::format("expected a list of {} numbers, e.g. [{}]", count, count == 2 ? "1, 2" : "1, 2, 3"));
  return out;
}

std::optional<std::filesystem::path> MapReader::path(const std::string& key) {
  const YAML::Node value = node(key);
  if (!value || value.IsNull()) return std::nullopt;
  if (!value.IsScalar() || value.Scalar().empty()) fail_at(value, key, "expected a file or folder path");
  const std::string where = fmt::format("{}:{}: key '{}'", file_.string(), line_of(value), full_key(key));
  const auto expanded = expand_variables(value.Scalar(), where);
  if (!expanded) return std::nullopt;
  std::filesystem::path p(*expanded);
  if (p.is_relative()) p = file_.parent_path() / p;
  return p.lexically_normal();
}

void MapReader::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (used_.count(key) == 0) {
      std::vector<std::string> known(used_.begin(), used_.end());
      throw Error(fmt::format("{}:{}: unknown key '{}'; the keys allowed here are: {}.", file_.string(),
                              line_of(it->first), full_key(key), join(known)));
    }
  }
}

}  // namespace ttool::render::recipe_yaml
