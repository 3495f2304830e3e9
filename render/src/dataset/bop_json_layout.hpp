#pragma once
// The text layout of our JSON files: one entry per line (like bop_toolkit's save_json), so files
// of thousands of images stay readable and diffable. Numbers print in nlohmann's shortest
// round-trip form, so the same values always give the same bytes.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace ttool::render::dataset {

// {"<key>": <compact value>, ...} with the keys in the order given (callers sort them by number,
// which a JSON object would not).
std::string keyed_json_text(const std::vector<std::pair<int, nlohmann::json>>& entries);

// An object whose array members are written one element per line, other members compactly, in
// key order.
std::string object_with_listed_arrays(const nlohmann::json& object);

}  // namespace ttool::render::dataset
