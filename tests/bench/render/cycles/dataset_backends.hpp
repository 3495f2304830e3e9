#pragma once
// The dataset path of both backends (`ttool render --backend embree|blender`, issue 9): the
// same recipe frames rendered by each, images/s and RMSE against each backend's own
// high-sample reference, side by side.
#include <filesystem>
#include <string>

namespace ttool::bench {

struct DatasetBenchOptions {
  std::filesystem::path recipe;   // e.g. recipes/render/classifier.yaml
  std::filesystem::path library;  // holds the recipe's tools
  std::string tool;               // empty: the recipe's own tools
  int count = 4;
  int size = 192;                 // output width and height (the recipe's output size is replaced)
  int spp = 16;
  int reference_spp = 256;
  int blender_batch = 16;
  std::filesystem::path out_dir;  // side_by_side_dataset.jpg and the work folders
};

// Prints the table for docs/benchmarks.md "Blender backend"; returns the process exit code.
int run_dataset_backends(const DatasetBenchOptions& options);

}  // namespace ttool::bench
