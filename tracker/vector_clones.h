// Functions whose loops the compiler vectorises can be compiled more than
// once, for wider vector instructions, with the copy chosen at run time by
// the processor (GCC's target_clones on x86-64; elsewhere one plain copy).
// Only for integer code, or float code without contractions, so that every
// copy computes the same values.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VIDX_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#define VIDX_HAVE_VECTOR_CLONES 1
#else
#define VIDX_VECTOR_CLONES
#define VIDX_HAVE_VECTOR_CLONES 0
#endif

namespace vidx {

// Whether the processor runs the widest copies (AVX-512: x86-64-v4).
inline bool WidestVectorClones() {
#if VIDX_HAVE_VECTOR_CLONES
  return __builtin_cpu_supports("x86-64-v4");
#else
  return false;
#endif
}

}  // namespace vidx
