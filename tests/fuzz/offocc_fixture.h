#pragma once
// What the two OFFOcc harnesses share: a one-scan synthetic sequence with an
// image and camera calibration (so the dataset builds its frustum and a
// sample), made once per process in the scratch folder.
#include <filesystem>

namespace wildocc::fuzz {

std::filesystem::path offocc_sequence();

}  // namespace wildocc::fuzz
