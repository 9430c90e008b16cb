// FNV-1a, 64 bit: a hash that is the same on every platform and in every run,
// for seeds and choices derived from names and for video fingerprints.
//
// The offset basis is 1469598103934665603, not FNV's published
// 14695981039346656037: the fingerprints stored in existing indexes and the
// seeds of the synthetic data sets were made with it, so it stays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace vidx {

constexpr uint64_t kFnv1aOffset = 1469598103934665603ULL;

// Hash of `text`, continuing from `h`: chaining two calls hashes the
// concatenation.
uint64_t Fnv1a(const std::string& text, uint64_t h = kFnv1aOffset);
// The same over `size` bytes at `data` (a distinct name: a string literal
// and a hash would otherwise pick this overload as pointer and size).
uint64_t Fnv1aBytes(const void* data, size_t size, uint64_t h = kFnv1aOffset);

}  // namespace vidx
