// libFuzzer entry point for the action_model target (body in fuzz/targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzActionModel(data, size);
  return 0;
}
