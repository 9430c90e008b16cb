#include "core/limits.h"

#include <cmath>
#include <cstdio>

namespace vidx {

Status CheckFrameSize(int64_t width, int64_t height, const std::string& what) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 1 || height < 1) return Status::InvalidArgument(what + ": frame size " + size + " is empty");
  if (width > kMaxFrameSidePx || height > kMaxFrameSidePx || width * height > kMaxFramePixels) {
    return Status::InvalidArgument(what + ": frame size " + size + " is beyond vidx's limit (sides up to " +
                                   std::to_string(kMaxFrameSidePx) + " px, " +
                                   std::to_string(kMaxFramePixels / 1000000) + " Mpx in all)");
  }
  return Status::Ok();
}

Status CheckBoxInFrame(const BoxPx& box, int frame_width, int frame_height, const std::string& what) {
  if (!std::isfinite(box.x) || !std::isfinite(box.y) || !std::isfinite(box.w) || !std::isfinite(box.h)) {
    return Status::InvalidArgument(what + " must be finite numbers x,y,w,h (image px)");
  }
  if (!(box.w > 0) || !(box.h > 0)) return Status::InvalidArgument(what + " needs w, h > 0 (image px)");
  const std::string frame = std::to_string(frame_width) + "x" + std::to_string(frame_height);
  if (box.w > 2.0 * frame_width || box.h > 2.0 * frame_height) {
    return Status::InvalidArgument(what + " is larger than twice the " + frame + " frame");
  }
  if (box.Right() <= 0 || box.Bottom() <= 0 || box.x >= frame_width || box.y >= frame_height) {
    return Status::InvalidArgument(what + " lies outside the " + frame + " frame");
  }
  return Status::Ok();
}

Status CheckLabel(const std::string& text, const std::string& what) {
  if (text.empty() || text.find_first_not_of(' ') == std::string::npos) {
    return Status::InvalidArgument(what + " must not be blank");
  }
  if (text.size() > kMaxLabelBytes) {
    return Status::InvalidArgument(what + " is longer than " + std::to_string(kMaxLabelBytes) + " bytes");
  }
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) {
      return Status::InvalidArgument(what + " '" + Printable(text) + "' holds a control character (tab, newline, ...)");
    }
  }
  if (text.front() == ' ' || text.back() == ' ') {
    return Status::InvalidArgument(what + " '" + text + "' starts or ends with a space");
  }
  return Status::Ok();
}

std::string Printable(const std::string& bytes, size_t max_bytes) {
  std::string out;
  for (size_t i = 0; i < bytes.size() && i < max_bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    }
  }
  if (bytes.size() > max_bytes) out += "...";
  return out;
}

}  // namespace vidx
