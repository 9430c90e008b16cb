// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320): the checksum of the
// action model file's payload (recognizer/action_model.h).
#pragma once

#include <cstddef>
#include <cstdint>

namespace vidx {

uint32_t Crc32(const char* data, size_t size);

}  // namespace vidx
