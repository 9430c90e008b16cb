// libFuzzer entry point for the eval_segment_csv target (body in fuzz/targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzEvalSegmentCsv(data, size);
  return 0;
}
