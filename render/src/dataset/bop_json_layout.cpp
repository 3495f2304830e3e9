#include "bop_json_layout.hpp"

namespace ttool::render::dataset {

std::string keyed_json_text(const std::vector<std::pair<int, nlohmann::json>>& entries) {
  std::string text = "{";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    text += i == 0 ? "\n" : ",\n";
    text += "  \"" + std::to_string(entries[i].first) + "\": " + entries[i].second.dump();
  }
  text += entries.empty() ? "}\n" : "\n}\n";
  return text;
}

std::string object_with_listed_arrays(const nlohmann::json& object) {
  std::string text = "{";
  bool first = true;
  for (const auto& [key, value] : object.items()) {
    text += first ? "\n" : ",\n";
    first = false;
    text += "  " + nlohmann::json(key).dump() + ": ";
    if (value.is_array() && !value.empty()) {
      text += "[";
      for (std::size_t i = 0; i < value.size(); ++i) text += (i == 0 ? "\n    " : ",\n    ") + value[i].dump();
      text += "\n  ]";
    } else {
      text += value.dump();
    }
  }
  text += first ? "}\n" : "\n}\n";
  return text;
}

}  // namespace ttool::render::dataset
