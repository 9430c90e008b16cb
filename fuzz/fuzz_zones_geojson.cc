// libFuzzer entry point for the zones_geojson target (body in fuzz/targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzZonesGeojson(data, size);
  return 0;
}
