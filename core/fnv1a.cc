#include "core/fnv1a.h"

namespace vidx {

uint64_t Fnv1aBytes(const void* data, size_t size, uint64_t h) {
  constexpr uint64_t kPrime = 1099511628211ULL;
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= bytes[i];
    h *= kPrime;
  }
  return h;
}

uint64_t Fnv1a(const std::string& text, uint64_t h) { return Fnv1aBytes(text.data(), text.size(), h); }

}  // namespace vidx
