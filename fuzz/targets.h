// Fuzz target bodies: each feeds arbitrary bytes to one parser of outside
// input and ignores the returned Status. The libFuzzer mains (fuzz_*.cc,
// built with -DVIDX_FUZZ=ON) and the corpus replay test (corpus_replay_test.cc,
// always built) call the same functions, so a crash kept in fuzz/corpus/
// fails the normal test suite too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vidx {

// Tsai calibration XML: Camera::FromTsaiXml.
void FuzzCameraXml(const uint8_t* data, size_t size);
// vidx camera JSON: Camera::FromJson.
void FuzzCameraJson(const uint8_t* data, size_t size);
// Scene knowledge JSON: ParseSceneJson, then the mask and entry test of what parsed.
void FuzzSceneJson(const uint8_t* data, size_t size);
// Zones files (GeoJSON): ParsePlacesGeoJson, then visits and crossings of a
// fixed path through every place that parsed.
void FuzzZonesGeojson(const uint8_t* data, size_t size);
// Action model file: ParseActionModel on the bytes as given, and again with
// the header's payload size and CRC-32 recomputed so that the payload parser
// is reached by mutated payloads.
void FuzzActionModel(const uint8_t* data, size_t size);
// BVH motion capture text: ParseBvh.
void FuzzBvh(const uint8_t* data, size_t size);
// MOTChallenge text: ParseMotText.
void FuzzMotText(const uint8_t* data, size_t size);
// Ground-truth segments (gt_segments.csv) of annotated footage, read by
// ReadAnnotatedVideos next to a fixed valid gt_tracks.txt and a tiny video.
void FuzzSegmentCsv(const uint8_t* data, size_t size);
// Ground-truth segments of `vidx eval segments --gt`: ParseSegmentCsv
// (eval/segment_csv.h), then what parsed scored against itself.
void FuzzEvalSegmentCsv(const uint8_t* data, size_t size);
// Annotated footage folder (ReadAnnotatedVideos): the bytes up to the first
// line "---" are gt_tracks.txt, the rest gt_segments.csv, next to a tiny video.
void FuzzAnnotated(const uint8_t* data, size_t size);
// Annotation formats (formats/): each reader on the bytes, and what it
// accepts written and read again (abort if that fails).
void FuzzCvatXml(const uint8_t* data, size_t size);  // ParseCvatXml
void FuzzKw18(const uint8_t* data, size_t size);     // ParseKw18
void FuzzGeoJson(const uint8_t* data, size_t size);  // ParseGeoJsonTrajectories
void FuzzElan(const uint8_t* data, size_t size);     // ParseElan at 25 fps
// The config file: `vidx index --config FILE --print-config` with the bytes as FILE.
void FuzzConfig(const uint8_t* data, size_t size);

// Target name (the fuzz/corpus/ folder name) -> body; nullptr if unknown.
using FuzzTarget = void (*)(const uint8_t* data, size_t size);
FuzzTarget FuzzTargetByName(const std::string& name);

}  // namespace vidx
