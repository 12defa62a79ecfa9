// The thesis's XML model file (fig. 5.2) with its matrices in text files
// beside it (one matrix row per line, values separated by spaces).
#pragma once

#include <filesystem>

#include "mesoscan/illumination/model.h"

namespace mesoscan {

// Reads `path` and the matrix files it names (relative to its folder). Accepts
// the thesis's root tag <multiplexedilluminaton> and the corrected spelling.
// A missing <demultiplex> is computed. Throws InputError naming the file.
Model ReadModel(const std::filesystem::path& path);

// Writes `path` plus <stem>.multiplex.txt and <stem>.demultiplex.txt beside it.
void WriteModel(const std::filesystem::path& path, const Model& model);

// Matrix text files.
Eigen::MatrixXf ReadMatrixText(const std::filesystem::path& path);
void WriteMatrixText(const std::filesystem::path& path,
                     const Eigen::MatrixXf& m);

}  // namespace mesoscan
