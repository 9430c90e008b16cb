// libFuzzer entry point for the geojson target (body in fuzz/format_targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzGeoJson(data, size);
  return 0;
}
