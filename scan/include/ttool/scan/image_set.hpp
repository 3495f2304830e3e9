#pragma once
// The photos of a scan: which files are there, which can be used, and why the others cannot.
#include <filesystem>
#include <string>
#include <vector>

namespace ttool::scan {

struct ImageRejection {
  std::string image;   // file name relative to the image folder
  std::string reason;  // one sentence with a hint
};

struct ImageInfo {
  std::string name;
  int width = 0;
  int height = 0;
  // Variance of the Laplacian of the grey image scaled to at most 1024 px on its long side.
  double sharpness = 0.0;
};

struct ImageCheckOptions {
  // A photo is blurry when its sharpness is below this fraction of the set's median.
  double blur_ratio = 0.2;
  // Two photos are duplicates when their 32 x 32 grey thumbnails differ by less than this on
  // average (grey levels of 255): the second adds no baseline and is dropped.
  double duplicate_grey_levels = 1.0;
  int min_images = 3;               // fewer usable photos than this is fatal
  double max_lost_fraction = 0.5;   // losing more than this fraction of the photos is fatal
};

struct ImageSet {
  std::filesystem::path dir;
  std::size_t found = 0;              // image files in the folder
  std::vector<ImageInfo> usable;      // by name
  std::vector<ImageRejection> rejected;
  std::vector<std::string> warnings;  // blurry photos (kept)
};

// The image files (.jpg .jpeg .png .tif .tiff .bmp, any case) directly in `dir`, sorted by name.
std::vector<std::string> list_images(const std::filesystem::path& dir);

// Reads every image: unreadable files, photos whose size differs from the most common one (one
// camera is assumed) and duplicates are rejected and named; blurry photos are kept with a warning.
// Throws ttool::Error naming the folder when it has no images, when fewer than min_images are
// usable, or when more than max_lost_fraction of them are lost.
ImageSet check_images(const std::filesystem::path& dir, const ImageCheckOptions& options = {});
// The min_images part of check_images alone, for callers that check other inputs in between
// (check_images with min_images = 1, then this).
void require_min_images(const ImageSet& set, const ImageCheckOptions& options);

}  // namespace ttool::scan
