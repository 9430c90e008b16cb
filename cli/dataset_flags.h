// The data-set argument and options shared by `vidx train` and `vidx eval
// actions` (datasets/dataset.h).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/cli.h"
#include "datasets/dataset.h"

namespace vidx {

// Adds the positional DATASET and the --mocap.* and --annotated.* options.
void AddDatasetOptions(CLI::App* sub, DatasetOptions* options, bool required = true);

// Detects and reads the data set, with a line on ctx.err before the kinds
// that take a while (rendering motion capture, cutting annotated footage).
// *kind is DatasetKindName of what was read.
StatusOr<std::vector<LabelledClip>> ReadDatasetForCommand(const DatasetOptions& options, CliContext& ctx,
                                                          std::string* kind);

}  // namespace vidx
