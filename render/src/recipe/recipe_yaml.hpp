#pragma once
// Strict reading of recipe YAML: every map refuses keys it does not know, every value is checked,
// and every error names the file, the line (from yaml-cpp's marks) and the dotted key.
#include <yaml-cpp/yaml.h>

#include <array>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ttool/render/recipe_random.hpp"

namespace ttool::render::recipe_yaml {

class MapReader {
 public:
  // `key_path` is the dotted path of this map in the recipe ("" for the top level).
  MapReader(const YAML::Node& node, std::filesystem::path file, std::string key_path);

  bool has(const std::string& key) const;
  // The raw node; marks the key as known.
  YAML::Node node(const std::string& key);
  MapReader map(const std::string& key);  // an absent key gives an empty map

  double number(const std::string& key, double fallback, double min, double max);
  int integer(const std::string& key, int fallback, int min, int max);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  // One of `choices`.
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& choices);
  // [min, max] with min ≤ max, both within [lo, hi]; a single number means [x, x].
  Range range(const std::string& key, const Range& fallback, double lo, double hi);
  std::vector<double> numbers(const std::string& key, std::size_t count);  // exactly `count`
  // A path: `${VAR}` expanded, relative to the recipe folder. nullopt when absent or when it
  // names an unset environment variable.
  std::optional<std::filesystem::path> path(const std::string& key);

  // Throws for the first key nobody asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  [[noreturn]] void fail_at(const YAML::Node& where, const std::string& key, const std::string& problem) const;
  std::string full_key(const std::string& key) const { return key_path_.empty() ? key : key_path_ + "." + key; }
  const std::filesystem::path& file() const { return file_; }

 private:
  YAML::Node node_;
  std::filesystem::path file_;
  std::string key_path_;
  std::set<std::string> used_;
};

// The line (1-based) of a node, for messages.
int line_of(const YAML::Node& node);

}  // namespace ttool::render::recipe_yaml
