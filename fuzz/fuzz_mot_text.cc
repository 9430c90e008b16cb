// libFuzzer entry point for the mot_text target (body in fuzz/targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzMotText(data, size);
  return 0;
}
