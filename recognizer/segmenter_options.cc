#include "recognizer/segmenter_options.h"

#include <algorithm>

#include "core/options.h"

namespace vidx {

Status SegmenterOptions::Validate() const { return ValidateRanges(*this, ""); }

}  // namespace vidx
