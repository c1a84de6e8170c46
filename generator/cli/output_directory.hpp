// Replacing a model's output folder as a whole, atomically (mechgen generate).
#pragma once

#include "emit/emitter.hpp"

#include <cstddef>
#include <filesystem>
#include <vector>

namespace mechgen::cli {

struct Replacement {
  bool up_to_date = false;  ///< the folder already held exactly these files: left alone
  size_t unchanged = 0;     ///< files whose content was already there (hard-linked, mtime kept)
};

/// Makes `folder` hold exactly `files` and nothing else. The files are written into a staging
/// folder beside it, synced, and swapped in with one rename, so that at any moment (kill -9
/// included) `folder` is either the previous generation or the new one. Throws IoError.
Replacement replace_directory(const std::filesystem::path& folder, const std::vector<GeneratedFile>& files);

}  // namespace mechgen::cli
