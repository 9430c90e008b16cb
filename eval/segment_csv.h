// Ground-truth action segments as CSV, the input of `vidx eval segments
// --gt`: a header row starting track,label,start_frame,end_frame, then one
// row per segment: track,label,start_frame,end_frame[,start_ms,end_ms], with
// 0-based inclusive frames (the format of the composite scenes'
// gt_segments.csv and of `vidx export segments --format csv` after its first
// columns are dropped).
#pragma once

#include <string>
#include <vector>

#include "core/status.h"
#include "core/types.h"

namespace vidx {

// Parses CSV text; `source` names it in messages ("<source>:<line>: ...").
// kCorrupt for a wrong header, a row that does not parse, an empty label,
// an end_frame before start_frame, or a frame outside 0..1e12. Empty lines
// are skipped.
StatusOr<std::vector<ActionSegment>> ParseSegmentCsv(const std::string& text, const std::string& source);

// Reads (core/files.h ReadTextFile: a regular file of bounded size) and
// parses the file at `path`; kNotFound when it does not exist.
StatusOr<std::vector<ActionSegment>> ReadSegmentCsv(const std::string& path);

}  // namespace vidx
