// The trained action model (thesis §4.2.2): the options it was trained with,
// the labels, the eigenspace (mean and eigenvectors) and the reference
// manifolds, with the MDA centroids made from them; and its versioned
// binary serialisation.
//
// Byte layout (all integers little-endian):
//   "VIDXACTM"               8-byte magic
//   u32 format_version       kActionModelFormatVersion
//   u64 payload_size         bytes that follow the checksum
//   u32 crc32                CRC-32 (IEEE 802.3) of the payload
//   payload: options text ("dotted.name=value" lines), labels, n, m, mean (f32[n]),
//            basis (f32[n*m], column-major), eigenvalues (f64), reference manifolds
//            (label index, group, source, T, f32[m*T], f64 speed [v2])), f64 recommended
//            rejection distance [v2], MDA centroids (u32 count = labels, then per
//            label u32 T and f32[m*T]) [v3]. Strings are u32 length + bytes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/status.h"
#include "recognizer/classifier.h"
#include "recognizer/eigenspace.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

// Version 2 adds each reference's travel speed; version 3 the MDA centroids,
// which loading would otherwise recompute (seconds of CPU for a large model).
// Version 1 and 2 files still load (speeds unknown; centroids computed).
inline constexpr uint32_t kActionModelFormatVersion = 3;

struct ActionModel {
  RecognizerOptions options;                  // As trained; feature extraction must match them.
  std::vector<std::string> labels;            // Class labels, sorted.
  Eigenspace eigenspace;                      // mu, Phi (n x m), eigenvalues.
  std::vector<ReferenceManifold> references;  // One per training sample, m x T each.
  std::vector<Eigen::MatrixXf> centroids;     // MDA centroid per label (m x T; from the references).
  // The rejection distance (4.10) recommended for sliding windows with this
  // model, measured by whoever made it (recognizer/track_segmenter.h uses it
  // unless --actions.reject_distance is given); 0 = none recorded.
  double reject_distance = 0;

  int num_eigenvectors() const { return eigenspace.size(); }
};

// Serialises the model into the byte layout above.
std::string SerializeActionModel(const ActionModel& model);

// Parses bytes made by SerializeActionModel. Fails with kCorrupt for a
// truncated or damaged buffer (bad magic, size, checksum or content), and
// kUnsupported for a format version or option this build does not know;
// the message says what is wrong and what to do.
StatusOr<ActionModel> ParseActionModel(const std::string& bytes);

// The model in the file at `path` (at most kMaxModelFileBytes): ParseActionModel
// of its bytes, the errors naming the file.
StatusOr<ActionModel> ReadActionModelFile(const std::string& path);

// The options as "dotted.name=value" lines (the form stored in the model),
// e.g. for provenance.
std::string OptionsToText(const RecognizerOptions& options);
// Reads OptionsToText output onto `options` (fields not mentioned keep their
// value). Fails on an unknown name or a value that does not parse.
Status OptionsFromText(const std::string& text, RecognizerOptions* options);

}  // namespace vidx
