#pragma once
// A writer killed between write_file_atomic's temporary file and its rename leaves
// ".<name>.tmp-XXXXXX" behind. Such a file is stale when its target is a shared file (written
// only under OUT/.lock, which the caller holds) or belongs to a frame whose record exists (that
// frame is complete and nobody writes it again); temporaries of frames still being written are
// left alone.
#include <filesystem>
#include <vector>

#include "frame_record.hpp"

namespace ttool::render::dataset {

// Returns how many files were removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& out_dir, const std::vector<FrameRecord>& records);

}  // namespace ttool::render::dataset
