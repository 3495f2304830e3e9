#include "ttool/scan/sfm.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/camera_io.hpp"
#include "ttool/core/error.hpp"
#include "ttool/scan/colmap_log.hpp"
#include "ttool/scan/colmap_process.hpp"

namespace ttool::scan {

Matcher parse_matcher(const std::string& name, const std::string& source) {
  if (name == "auto") return Matcher::Automatic;
  if (name == "exhaustive") return Matcher::Exhaustive;
  if (name == "sequential") return Matcher::Sequential;
  if (name == "board") return Matcher::Board;
  throw Error(fmt::format("{} '{}' is not a matcher; use auto, exhaustive, sequential or board.", source, name));
}

namespace {

struct ColmapCameraArgs {
  std::string model;
  std::string params;  // comma-separated, COLMAP's pixel convention
};

// The smallest COLMAP model that holds the calibration exactly, and its parameters.
ColmapCameraArgs colmap_camera_args(const Camera& camera) {
  std::istringstream tokens(format_colmap_camera_line(1, camera));
  std::string id, width, height, value;
  ColmapCameraArgs args;
  tokens >> id >> args.model >> width >> height;
  while (tokens >> value) args.params += (args.params.empty() ? "" : ",") + value;
  return args;
}

class Runner {
 public:
  Runner(std::filesystem::path exe, std::filesystem::path logs, bool progress)
      : exe_(std::move(exe)), logs_(std::move(logs)), progress_(progress) {}

  void run(const std::string& command, std::vector<std::string> args, ColmapStage stage, const std::string& label,
           std::size_t images) {
    args.insert(args.begin(), command);
    const auto log = logs_ / (command + ".log");
    ColmapProgress bar(stage, label, images);
    const ColmapRun r = run_colmap(exe_, args, log, [&](const std::string& line) {
      spdlog::debug("colmap: {}", line);
      if (progress_) bar.line(line);
    });
    bar.finish();
    if (r.exit_code != 0) {
      std::string last;
      for (auto it = r.last_lines.rbegin(); it != r.last_lines.rend(); ++it)
        if (it->find_first_not_of(" =") != std::string::npos) {
          last = *it;
          break;
        }
      throw Error(fmt::format("COLMAP's {} failed with exit code {} (its last line: \"{}\"); read {} for the whole "
                              "output.",
                              command, r.exit_code, last, log.string()));
    }
  }

  std::string version() {
    std::string version;
    run_colmap(exe_, {"-h"}, logs_ / "version.log", [&](const std::string& line) {
      if (version.empty() && line.rfind("COLMAP ", 0) == 0) version = line;
    });
    return version.empty() ? "unknown" : version;
  }

 private:
  std::filesystem::path exe_;
  std::filesystem::path logs_;
  bool progress_;
};

// The mapper on the matches in the database, and its models read back into `result`.
void map_from_database(Runner& runner, const std::filesystem::path& images_dir, const std::vector<std::string>& names,
                       const std::filesystem::path& scratch, const SfmOptions& options, SfmResult& result) {
  namespace fs = std::filesystem;
  const fs::path database = scratch / "database.db";
  const fs::path sparse = scratch / "sparse";
  const fs::path logs = scratch / "logs";
  const std::string threads = std::to_string(options.threads);
  const std::string seed = std::to_string(options.random_seed);
  // The mapper appends models to what it finds there.
  fs::remove_all(sparse);
  fs::create_directories(sparse);
  result.models.clear();
  result.unregistered.clear();
  result.outside_chosen_model.clear();
  std::vector<std::string> map{"--database_path", database.string(), "--image_path", images_dir.string(),
                               "--output_path", sparse.string(), "--random_seed", seed};
  if (!options.colmap_defaults) {
    // COLMAP drops models under 10 photos by default; a small scan is still a scan.
    map.insert(map.end(), {"--Mapper.num_threads", threads, "--Mapper.min_model_size", "3"});
    if (options.camera.calibration && !options.camera.refine) {
      map.insert(map.end(), {"--Mapper.ba_refine_focal_length", "0", "--Mapper.ba_refine_principal_point", "0",
                             "--Mapper.ba_refine_extra_params", "0"});
    }
  }
  runner.run("mapper", map, ColmapStage::Mapping, "COLMAP mapping", names.size());

  std::vector<std::pair<fs::path, SparseModel>> models;
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(sparse))
    if (entry.is_directory() && has_sparse_model(entry.path())) dirs.push_back(entry.path());
  // Numeric order (0, 1, ..., 10), as the mapper numbers them.
  std::sort(dirs.begin(), dirs.end(), [](const fs::path& a, const fs::path& b) {
    const auto sa = a.filename().string(), sb = b.filename().string();
    return sa.size() != sb.size() ? sa.size() < sb.size() : sa < sb;
  });
  for (const auto& d : dirs) models.emplace_back(d, read_sparse_model(d));
  if (models.empty()) {
    throw Error(fmt::format("COLMAP's mapper built no model from the {} photos in {}: no pair of them shares enough "
                            "matched features; take photos with more overlap (every part of the object in 3 or more "
                            "photos), more texture in view and less motion blur, and read {} for details.",
                            names.size(), images_dir.string(), (logs / "mapper.log").string()));
  }
  std::stable_sort(models.begin(), models.end(), [](const auto& a, const auto& b) {
    return a.second.images.size() > b.second.images.size();
  });
  std::set<std::string> in_any;
  for (const auto& [dir, m] : models) {
    std::vector<std::string> in_model;
    for (const auto& [id, image] : m.images) in_model.push_back(image.name);
    std::sort(in_model.begin(), in_model.end());
    // With several threads the mapper sometimes rebuilds part of a finished model from another
    // initial pair; such a model holds no photo the larger one lacks, so it is not a disconnected set.
    const bool repeats_larger_model = !result.models.empty() &&
        std::all_of(in_model.begin(), in_model.end(), [&](const std::string& n) { return in_any.count(n) > 0; });
    if (repeats_larger_model) continue;
    in_any.insert(in_model.begin(), in_model.end());
    result.models.push_back(std::move(in_model));
  }
  const std::set<std::string> chosen(result.models.front().begin(), result.models.front().end());
  for (const auto& n : names) {
    if (!in_any.count(n)) result.unregistered.push_back(n);
    if (!chosen.count(n)) result.outside_chosen_model.push_back(n);
  }
  result.model = std::move(models.front().second);
}

}  // namespace

SfmResult run_sfm(const std::filesystem::path& images_dir, const std::vector<std::string>& names,
                  const std::filesystem::path& scratch, const SfmOptions& options) {
  const auto exe = find_colmap(options.colmap);
  namespace fs = std::filesystem;
  const fs::path database = scratch / "database.db";
  const fs::path logs = scratch / "logs";
  // COLMAP skips photos already in a database: start clean (map_from_database clears the models).
  fs::remove(database);
  fs::remove(scratch / "database.db-shm");
  fs::remove(scratch / "database.db-wal");
  fs::remove_all(logs);
  fs::create_directories(logs);
  std::string list;
  for (const auto& n : names) list += n + "\n";
  write_file_atomic(scratch / "image_list.txt", list);

  SfmResult result;
  Runner runner(exe, logs, options.progress);
  result.colmap_version = runner.version();
  const std::string threads = std::to_string(options.threads);
  const std::string seed = std::to_string(options.random_seed);

  std::vector<std::string> extract{"--database_path", database.string(), "--image_path", images_dir.string(),
                                   "--image_list_path", (scratch / "image_list.txt").string(),
                                   "--SiftExtraction.use_gpu", "0", "--random_seed", seed};
  if (options.colmap_defaults) {
    result.camera_model = "SIMPLE_RADIAL";
  } else {
    extract.insert(extract.end(), {"--ImageReader.single_camera", "1", "--SiftExtraction.num_threads", threads,
                                   "--SiftExtraction.max_num_features", std::to_string(options.max_features),
                                   "--SiftExtraction.max_image_size", std::to_string(options.max_image_size)});
    if (options.camera.calibration) {
      const ColmapCameraArgs cam = colmap_camera_args(*options.camera.calibration);
      result.camera_model = cam.model;
      extract.insert(extract.end(), {"--ImageReader.camera_model", cam.model, "--ImageReader.camera_params", cam.params});
    } else {
      result.camera_model = options.camera.fisheye ? "OPENCV_FISHEYE" : "OPENCV";
      extract.insert(extract.end(), {"--ImageReader.camera_model", result.camera_model});
    }
    if (options.masks) {
      if (!fs::is_directory(*options.masks)) {
        throw Error(fmt::format("the mask folder {} (--masks) does not exist; give a folder with NAME.png per photo.",
                                options.masks->string()));
      }
      extract.insert(extract.end(), {"--ImageReader.mask_path", options.masks->string()});
    }
  }
  runner.run("feature_extractor", extract, ColmapStage::Features, "COLMAP features", names.size());

  std::vector<std::string> match{"--database_path", database.string(), "--SiftMatching.use_gpu", "0",
                                 "--random_seed", seed};
  if (!options.colmap_defaults) match.insert(match.end(), {"--SiftMatching.num_threads", threads});
  const std::size_t n = names.size();
  if (!options.colmap_defaults && options.matcher == Matcher::Board) {
    if (options.pairs.empty()) throw Error("the board matcher was given no photo pairs to match; use --matcher exhaustive.");
    std::string text;
    for (const auto& [a, b] : options.pairs) text += a + " " + b + "\n";
    write_file_atomic(scratch / "match_pairs.txt", text);
    result.matcher = "board";
    result.pairs_matched = options.pairs.size();
    match.insert(match.end(), {"--match_list_path", (scratch / "match_pairs.txt").string(), "--match_type", "pairs"});
    runner.run("matches_importer", match, ColmapStage::Matching, "COLMAP matching", n);
  } else {
    const bool exhaustive = options.colmap_defaults || options.matcher == Matcher::Exhaustive ||
                            options.matcher == Matcher::Board ||
                            (options.matcher == Matcher::Automatic && static_cast<int>(n) <= options.exhaustive_max_images);
    result.matcher = exhaustive ? "exhaustive" : "sequential";
    result.pairs_matched = exhaustive ? n * (n - 1) / 2 : 0;
    runner.run(result.matcher + "_matcher", match, ColmapStage::Matching, "COLMAP matching", n);
  }

  map_from_database(runner, images_dir, names, scratch, options, result);
  return result;
}

SfmResult remap_sfm(const std::filesystem::path& images_dir, const std::vector<std::string>& names,
                    const std::filesystem::path& scratch, const SfmOptions& options, SfmResult previous) {
  Runner runner(find_colmap(options.colmap), scratch / "logs", options.progress);
  map_from_database(runner, images_dir, names, scratch, options, previous);
  return previous;
}

}  // namespace ttool::scan
