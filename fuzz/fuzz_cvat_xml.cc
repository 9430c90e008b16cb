// libFuzzer entry point for the cvat_xml target (body in fuzz/format_targets.cc).
#include "fuzz/targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  vidx::FuzzCvatXml(data, size);
  return 0;
}
