// libFuzzer entry point for the scene_json target (body in fuzz/targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzSceneJson(data, size);
  return 0;
}
