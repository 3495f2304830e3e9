#include "ttool/scan/image_set.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"

namespace ttool::scan {

namespace {

bool is_image_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".bmp";
}

double laplacian_variance(const cv::Mat& grey) {
  cv::Mat small = grey;
  const int long_side = std::max(grey.cols, grey.rows);
  if (long_side > 1024) {
    const double s = 1024.0 / long_side;
    cv::resize(grey, small, cv::Size(), s, s, cv::INTER_AREA);
  }
  cv::Mat lap;
  cv::Laplacian(small, lap, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0] * stddev[0];
}

bool is_jpeg_name(const std::string& name) {
  std::string ext = std::filesystem::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg";
}

// libjpeg decodes a truncated JPEG with a warning and fills the missing rows with grey, so
// OpenCV returns an image; the end-of-image marker after the last start-of-scan tells. (Data
// that phones append after the end marker, such as motion-photo videos, still ends the JPEG.)
bool jpeg_is_truncated(const std::string& bytes) {
  const std::size_t scan = bytes.rfind("\xFF\xDA");
  return scan == std::string::npos || bytes.find("\xFF\xD9", scan) == std::string::npos;
}

std::string join_names(const std::vector<ImageRejection>& r) {
  std::string s;
  for (std::size_t i = 0; i < r.size(); ++i) s += (i ? "; " : "") + r[i].image + " (" + r[i].reason + ")";
  return s;
}

}  // namespace

std::vector<std::string> list_images(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw Error(fmt::format("the image folder {} does not exist or is not a folder; give the folder that holds the "
                            "photos.",
                            dir.string()));
  }
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && is_image_name(entry.path())) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

ImageSet check_images(const std::filesystem::path& dir, const ImageCheckOptions& options) {
  ImageSet set;
  set.dir = dir;
  const auto names = list_images(dir);
  set.found = names.size();
  if (names.empty()) {
    throw Error(fmt::format("{} holds no images (.jpg, .jpeg, .png, .tif, .tiff or .bmp); give the folder that holds "
                            "the photos.",
                            dir.string()));
  }
  struct Read {
    ImageInfo info;
    cv::Mat thumbnail;
  };
  std::vector<Read> read;
  for (const auto& name : names) {
    std::string bytes;
    try {
      bytes = read_file(dir / name);
    } catch (const Error&) {
      set.rejected.push_back({name, "the file cannot be read (check its permissions)"});
      continue;
    }
    if (is_jpeg_name(name) && bytes.rfind("\xFF\xD8", 0) == 0 && jpeg_is_truncated(bytes)) {
      set.rejected.push_back({name, "the JPEG is truncated (it has no end-of-image marker); copy it again from the "
                                    "camera or delete it"});
      continue;
    }
    const std::vector<unsigned char> buffer(bytes.begin(), bytes.end());
    cv::Mat grey = buffer.empty() ? cv::Mat() : cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
    if (grey.empty()) {
      set.rejected.push_back({name, "the file cannot be decoded as an image (corrupt or truncated); copy it again "
                                    "from the camera or delete it"});
      continue;
    }
    Read r;
    r.info = {name, grey.cols, grey.rows, laplacian_variance(grey)};
    cv::Mat thumb;
    cv::resize(grey, thumb, cv::Size(32, 32), 0, 0, cv::INTER_AREA);
    thumb.convertTo(r.thumbnail, CV_64F);
    read.push_back(std::move(r));
  }

  // One camera for the whole scan: the most common size wins, ties to the larger image.
  std::map<std::pair<int, int>, int> sizes;
  for (const auto& r : read) ++sizes[{r.info.width, r.info.height}];
  std::pair<int, int> size{0, 0};
  int best = 0;
  for (const auto& [s, count] : sizes)
    if (count >= best) best = count, size = s;

  std::vector<const Read*> kept;
  for (const auto& r : read) {
    if (std::make_pair(r.info.width, r.info.height) != size) {
      set.rejected.push_back({r.info.name, fmt::format("its size {}x{} differs from the other photos' {}x{}, and one "
                                                       "camera is assumed; take every photo with the same camera and "
                                                       "settings",
                                                       r.info.width, r.info.height, size.first, size.second)});
      continue;
    }
    const Read* twin = nullptr;
    for (const Read* k : kept) {
      if (cv::norm(r.thumbnail, k->thumbnail, cv::NORM_L1) / (32.0 * 32.0) < options.duplicate_grey_levels) {
        twin = k;
        break;
      }
    }
    if (twin) {
      set.rejected.push_back({r.info.name, fmt::format("it duplicates {}, which adds no new viewpoint; move the "
                                                       "camera between photos",
                                                       twin->info.name)});
      continue;
    }
    kept.push_back(&r);
  }
  for (const Read* k : kept) set.usable.push_back(k->info);

  if (!set.usable.empty()) {
    std::vector<double> s;
    for (const auto& u : set.usable) s.push_back(u.sharpness);
    std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
    const double median = s[s.size() / 2];
    for (const auto& u : set.usable) {
      if (u.sharpness < options.blur_ratio * median) {
        set.warnings.push_back(fmt::format("{} looks blurry (variance of the Laplacian {:.1f}, the photos' median "
                                           "{:.1f}); it is kept, but retake it with a faster shutter or better focus "
                                           "if it fails to register",
                                           u.name, u.sharpness, median));
      }
    }
  }
  std::sort(set.rejected.begin(), set.rejected.end(),
            [](const ImageRejection& a, const ImageRejection& b) { return a.image < b.image; });

  if (static_cast<double>(set.rejected.size()) > options.max_lost_fraction * static_cast<double>(set.found)) {
    throw Error(fmt::format("{} of the {} images in {} cannot be used ({}), more than {:.0f} %; fix or replace those "
                            "files before scanning.",
                            set.rejected.size(), set.found, dir.string(), join_names(set.rejected),
                            100.0 * options.max_lost_fraction));
  }
  require_min_images(set, options);
  return set;
}

void require_min_images(const ImageSet& set, const ImageCheckOptions& options) {
  const std::size_t usable = set.usable.size();
  if (static_cast<int>(usable) < options.min_images) {
    throw Error(fmt::format("only {} of the {} images in {} are usable{}{} but structure from motion needs at least {}; "
                            "take more overlapping photos (20 or more, all around the object).",
                            usable, set.found, set.dir.string(), set.rejected.empty() ? "" : " (rejected: ",
                            set.rejected.empty() ? "" : join_names(set.rejected) + ")", options.min_images));
  }
}

}  // namespace ttool::scan
