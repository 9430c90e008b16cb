#include "core/types.h"

#include <algorithm>

#include "core/enum_names.h"

namespace vidx {

double IntersectionArea(const BoxPx& a, const BoxPx& b) {
  const double w = std::min(a.Right(), b.Right()) - std::max(a.x, b.x);
  const double h = std::min(a.Bottom(), b.Bottom()) - std::max(a.y, b.y);
  return (w > 0 && h > 0) ? w * h : 0.0;
}

double IoU(const BoxPx& a, const BoxPx& b) {
  const double inter = IntersectionArea(a, b);
  const double uni = a.Area() + b.Area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

const char* BlobEventKindName(BlobEventKind kind) {
  static constexpr EnumName<BlobEventKind> kNames[] = {{BlobEventKind::kAppear, "appear"},
                                                       {BlobEventKind::kVanish, "vanish"},
                                                       {BlobEventKind::kSplit, "split"},
                                                       {BlobEventKind::kMerge, "merge"}};
  return NameIn(kNames, kind, "unknown");
}

}  // namespace vidx
