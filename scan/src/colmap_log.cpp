#include "ttool/scan/colmap_log.hpp"

#include <charconv>

namespace ttool::scan {

namespace {

// Reads an unsigned number at `pos`, moving past it.
std::optional<std::size_t> number_at(std::string_view s, std::size_t& pos) {
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(s.data() + pos, s.data() + s.size(), value);
  if (ec != std::errc()) return std::nullopt;
  pos = static_cast<std::size_t>(end - s.data());
  return value;
}

bool skip(std::string_view s, std::size_t& pos, std::string_view text) {
  if (s.substr(pos, text.size()) != text) return false;
  pos += text.size();
  return true;
}

// "PREFIX[a/b" -> (a, b)
std::optional<LogProgress> fraction_after(std::string_view line, std::string_view prefix) {
  std::size_t pos = 0;
  if (!skip(line, pos, prefix)) return std::nullopt;
  const auto a = number_at(line, pos);
  if (!a || !skip(line, pos, "/")) return std::nullopt;
  const auto b = number_at(line, pos);
  if (!b || *b == 0) return std::nullopt;
  return LogProgress{*a, *b};
}

}  // namespace

std::optional<LogProgress> parse_colmap_progress(ColmapStage stage, std::string_view line, std::size_t images) {
  switch (stage) {
    case ColmapStage::Features:
      return fraction_after(line, "Processed file [");
    case ColmapStage::Matching: {
      if (auto image = fraction_after(line, "Matching image [")) return image;
      // "Matching block [i/B, j/B]": blocks run row by row. A pair list is "Matching block [i/B]".
      auto row = fraction_after(line, "Matching block [");
      if (!row) return std::nullopt;
      const std::size_t comma = line.find(", ");
      if (comma == std::string_view::npos) return row;
      auto col = fraction_after(line.substr(comma), ", ");
      if (!col) return std::nullopt;
      return LogProgress{(row->done - 1) * col->total + col->done, row->total * col->total};
    }
    case ColmapStage::Mapping: {
      if (line.rfind("Initializing with image pair", 0) == 0) return LogProgress{2, images};
      std::size_t pos = 0;
      if (!skip(line, pos, "Registering image #")) return std::nullopt;
      if (!number_at(line, pos) || !skip(line, pos, " (")) return std::nullopt;
      const auto k = number_at(line, pos);
      if (!k) return std::nullopt;
      return LogProgress{*k, images};
    }
  }
  return std::nullopt;
}

ColmapProgress::ColmapProgress(ColmapStage stage, std::string label, std::size_t images)
    : stage_(stage), label_(std::move(label)), images_(images) {
  // Photos are counted from the start, so the bar's rate is right; matching learns its total
  // from the first line.
  if (stage_ != ColmapStage::Matching && images_ > 0) bar_ = std::make_unique<ProgressBar>(label_, images_, "images");
}

void ColmapProgress::line(const std::string& text) {
  const auto p = parse_colmap_progress(stage_, text, images_);
  if (!p) return;
  if (!bar_) bar_ = std::make_unique<ProgressBar>(label_, p->total, stage_ == ColmapStage::Matching ? "steps" : "images");
  const std::size_t done = std::min(p->done, p->total);
  if (done > shown_) {
    bar_->advance(done - shown_);
    shown_ = done;
  }
}

void ColmapProgress::finish() {
  if (bar_) bar_->finish();
}

}  // namespace ttool::scan
