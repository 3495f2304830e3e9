#pragma once
// The contact sheet mosaic.jpg: a person's quick look at a dataset. Each frame leaves a small
// thumbnail (visible masks outlined in a colour per obj_id, tool ids written in that colour);
// finalize() tiles up to kMosaicMaxImages of them, evenly spread over the sorted frames.
#include <cstddef>
#include <vector>

#include "image_codec.hpp"
#include "ttool/render/dataset_frame.hpp"

namespace ttool::render::dataset {

inline constexpr int kThumbnailWidth = 240;
inline constexpr int kThumbnailHeight = 180;
inline constexpr int kMosaicColumns = 8;
inline constexpr std::size_t kMosaicMaxImages = 64;

Image8 make_thumbnail(const DatasetFrame& frame);

// Indices into `count` sorted frames: all of them up to kMosaicMaxImages, else evenly spread.
std::vector<std::size_t> mosaic_picks(std::size_t count);

// Tiles thumbnails row by row, kMosaicColumns per row, 2 px apart.
Image8 tile_mosaic(const std::vector<Image8>& thumbnails);

}  // namespace ttool::render::dataset
