#include "synth/bvh.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/enum_names.h"

namespace vidx {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Splits text into whitespace-separated tokens that remember their line.
class Tokenizer {
 public:
  Tokenizer(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  // Next token, or empty at the end of the text.
  std::string_view Next() {
    SkipSpace();
    const size_t begin = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    token_line_ = line_;
    return std::string_view(text_).substr(begin, pos_ - begin);
  }

  // Rest of the current line (after the last token), used for frame rows.
  std::string_view RestOfLine() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) ++pos_;
    const size_t begin = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    token_line_ = line_;
    return std::string_view(text_).substr(begin, pos_ - begin);
  }

  // Moves to the start of the next non-empty line; false at the end.
  bool NextNonEmptyLine() {
    SkipSpace();
    return pos_ < text_.size();
  }

  int line() const { return token_line_; }

  Status Error(const std::string& what) const {
    return Status::Corrupt(source_ + ":" + std::to_string(token_line_) + ": " + what);
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  const std::string& text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

bool ParseDouble(std::string_view token, double* value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto result = std::from_chars(token.data(), token.data() + token.size(), *value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

bool ParseChannel(std::string_view token, BvhChannel* channel) {
  struct Entry {
    const char* name;
    BvhChannel channel;
  };
  static const Entry kEntries[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition},
      {"Zposition", BvhChannel::kZposition}, {"Xrotation", BvhChannel::kXrotation},
      {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation},
  };
  for (const Entry& e : kEntries) {
    if (token == e.name) {
      *channel = e.channel;
      return true;
    }
  }
  return false;
}

Status ExpectToken(Tokenizer& tok, std::string_view expected) {
  const std::string_view t = tok.Next();
  if (t != expected) {
    return tok.Error("expected '" + std::string(expected) + "', found '" +
                     (t.empty() ? std::string("end of text") : std::string(t)) + "'");
  }
  return Status::Ok();
}

Status ReadVector(Tokenizer& tok, Eigen::Vector3d* v) {
  for (int i = 0; i < 3; ++i) {
    const std::string_view t = tok.Next();
    if (!ParseDouble(t, &(*v)[i])) {
      return tok.Error("expected a number in OFFSET, found '" + std::string(t) + "'");
    }
  }
  return Status::Ok();
}

// Parses the body of a joint after its name: "{ OFFSET ... CHANNELS ... children }".
Status ParseJointBody(Tokenizer& tok, int index, BvhMotion* motion, int depth) {
  constexpr int kMaxDepth = 256;
  if (depth > kMaxDepth) return tok.Error("hierarchy nested deeper than 256 joints");
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "{"));
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "OFFSET"));
  Eigen::Vector3d offset;
  VIDX_RETURN_IF_ERROR(ReadVector(tok, &offset));
  motion->joints[index].offset = offset;
  if (motion->joints[index].end_site) {
    return ExpectToken(tok, "}");
  }
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "CHANNELS"));
  const std::string_view count_token = tok.Next();
  double count_value = 0;
  if (!ParseDouble(count_token, &count_value) || count_value < 0 || count_value > 6 ||
      count_value != std::floor(count_value)) {
    return tok.Error("expected a channel count 0..6, found '" + std::string(count_token) + "'");
  }
  const int count = static_cast<int>(count_value);
  motion->joints[index].first_channel = motion->channel_count;
  for (int c = 0; c < count; ++c) {
    const std::string_view t = tok.Next();
    BvhChannel channel;
    if (!ParseChannel(t, &channel)) {
      return tok.Error("joint '" + motion->joints[index].name + "' declares " + std::to_string(count) +
                       " channels but '" + std::string(t) + "' is not a channel name");
    }
    motion->joints[index].channels.push_back(channel);
  }
  motion->channel_count += count;

  while (true) {
    const std::string_view t = tok.Next();
    if (t == "}") return Status::Ok();
    const bool is_end = (t == "End");
    if (t != "JOINT" && !is_end) {
      return tok.Error("expected JOINT, End Site or '}' in joint '" + motion->joints[index].name + "', found '" +
                       (t.empty() ? std::string("end of text") : std::string(t)) + "'");
    }
    BvhJoint child;
    child.parent = index;
    if (is_end) {
      VIDX_RETURN_IF_ERROR(ExpectToken(tok, "Site"));
      child.end_site = true;
      child.name = motion->joints[index].name + "_End";
    } else {
      const std::string_view name = tok.Next();
      if (name.empty() || name == "{") return tok.Error("JOINT without a name");
      child.name = std::string(name);
    }
    const int child_index = static_cast<int>(motion->joints.size());
    motion->joints.push_back(std::move(child));
    motion->joints[index].children.push_back(child_index);
    VIDX_RETURN_IF_ERROR(ParseJointBody(tok, child_index, motion, depth + 1));
  }
}

Eigen::Matrix3d AxisRotation(BvhChannel channel, double degrees) {
  const double radians = degrees * kPi / 180.0;
  switch (channel) {
    case BvhChannel::kXrotation:
      return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitX()).toRotationMatrix();
    case BvhChannel::kYrotation:
      return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()).toRotationMatrix();
    case BvhChannel::kZrotation:
      return Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    default:
      return Eigen::Matrix3d::Identity();
  }
}

}  // namespace

const char* BvhChannelName(BvhChannel channel) {
  static constexpr EnumName<BvhChannel> kNames[] = {
      {BvhChannel::kXposition, "Xposition"}, {BvhChannel::kYposition, "Yposition"},
      {BvhChannel::kZposition, "Zposition"}, {BvhChannel::kXrotation, "Xrotation"},
      {BvhChannel::kYrotation, "Yrotation"}, {BvhChannel::kZrotation, "Zrotation"}};
  return NameIn(kNames, channel, "unknown");
}

int BvhMotion::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

StatusOr<BvhMotion> ParseBvh(const std::string& text, const std::string& source) {
  BvhMotion motion;
  motion.source = source;
  Tokenizer tok(text, source);

  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "HIERARCHY"));
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "ROOT"));
  const std::string_view root_name = tok.Next();
  if (root_name.empty() || root_name == "{") return tok.Error("ROOT without a name");
  BvhJoint root;
  root.name = std::string(root_name);
  motion.joints.push_back(std::move(root));
  VIDX_RETURN_IF_ERROR(ParseJointBody(tok, 0, &motion, 0));

  const std::string_view motion_token = tok.Next();
  if (motion_token == "ROOT") {
    return tok.Error("a second ROOT is not supported (one skeleton per file)");
  }
  if (motion_token != "MOTION") {
    return tok.Error("expected MOTION after the hierarchy, found '" +
                     (motion_token.empty() ? std::string("end of text") : std::string(motion_token)) + "'");
  }
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "Frames:"));
  const std::string_view frames_token = tok.Next();
  double frames_value = 0;
  if (!ParseDouble(frames_token, &frames_value) || frames_value < 0 || frames_value != std::floor(frames_value)) {
    return tok.Error("expected a frame count, found '" + std::string(frames_token) + "'");
  }
  // Checked before the cast; a day of motion capture at 120 Hz is about 1e7 frames.
  constexpr double kMaxFrames = 1e8;
  if (frames_value > kMaxFrames) {
    return tok.Error("frame count " + std::string(frames_token) + " is more than 1e8");
  }
  const long frame_count = static_cast<long>(frames_value);
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "Frame"));
  VIDX_RETURN_IF_ERROR(ExpectToken(tok, "Time:"));
  const std::string_view time_token = tok.Next();
  if (!ParseDouble(time_token, &motion.frame_time_s) || !(motion.frame_time_s > 0)) {
    return tok.Error("expected a positive frame time in seconds, found '" + std::string(time_token) + "'");
  }

  // The count comes from the file: reserve no more than a modest amount up front.
  motion.frames.reserve(static_cast<size_t>(std::min(frame_count, 100000L)));
  for (long f = 0; f < frame_count; ++f) {
    if (!tok.NextNonEmptyLine()) {
      return tok.Error("'Frames: " + std::to_string(frame_count) + "' but the text ends after " + std::to_string(f) +
                       " frame rows");
    }
    const std::string_view row = tok.RestOfLine();
    std::vector<double> values;
    values.reserve(static_cast<size_t>(motion.channel_count));
    size_t p = 0;
    while (p < row.size()) {
      while (p < row.size() && (row[p] == ' ' || row[p] == '\t' || row[p] == '\r')) ++p;
      if (p >= row.size()) break;
      size_t q = p;
      while (q < row.size() && row[q] != ' ' && row[q] != '\t' && row[q] != '\r') ++q;
      double v = 0;
      if (!ParseDouble(row.substr(p, q - p), &v)) {
        return tok.Error("frame " + std::to_string(f) + ": '" + std::string(row.substr(p, q - p)) +
                         "' is not a number");
      }
      values.push_back(v);
      p = q;
    }
    if (static_cast<int>(values.size()) != motion.channel_count) {
      return tok.Error("frame " + std::to_string(f) + " has " + std::to_string(values.size()) +
                       " values but the hierarchy declares " + std::to_string(motion.channel_count) + " channels");
    }
    motion.frames.push_back(std::move(values));
  }
  if (tok.NextNonEmptyLine()) {
    tok.RestOfLine();
    return tok.Error("more frame rows than 'Frames: " + std::to_string(frame_count) + "'");
  }
  return motion;
}

StatusOr<BvhMotion> ReadBvhFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError("cannot open BVH file " + path);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::IoError("cannot read BVH file " + path);
  return ParseBvh(buffer.str(), path);
}

Eigen::Matrix3d LocalRotation(const BvhMotion& motion, int joint, int frame) {
  VIDX_CHECK(joint >= 0 && joint < static_cast<int>(motion.joints.size())) << "joint " << joint;
  VIDX_CHECK(frame >= 0 && frame < motion.frame_count()) << "frame " << frame;
  const BvhJoint& j = motion.joints[joint];
  const std::vector<double>& row = motion.frames[frame];
  // R = R_a1(v1) * R_a2(v2) * ... in channel order.
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (size_t c = 0; c < j.channels.size(); ++c) {
    const BvhChannel ch = j.channels[c];
    if (ch == BvhChannel::kXrotation || ch == BvhChannel::kYrotation || ch == BvhChannel::kZrotation) {
      r = r * AxisRotation(ch, row[j.first_channel + c]);
    }
  }
  return r;
}

BvhPose ForwardKinematics(const BvhMotion& motion, int frame, BvhPositionMode mode) {
  VIDX_CHECK(frame >= 0 && frame < motion.frame_count()) << "frame " << frame << " of " << motion.frame_count();
  const size_t n = motion.joints.size();
  BvhPose pose;
  pose.positions.resize(n);
  pose.orientations.resize(n);
  const std::vector<double>& row = motion.frames[frame];
  for (size_t i = 0; i < n; ++i) {
    const BvhJoint& j = motion.joints[i];
    // Local translation: OFFSET, with position channels replacing or adding to it.
    Eigen::Vector3d t = j.offset;
    bool has_position = false;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t c = 0; c < j.channels.size(); ++c) {
      const double v = row[j.first_channel + c];
      switch (j.channels[c]) {
        case BvhChannel::kXposition:
          p.x() = v;
          has_position = true;
          break;
        case BvhChannel::kYposition:
          p.y() = v;
          has_position = true;
          break;
        case BvhChannel::kZposition:
          p.z() = v;
          has_position = true;
          break;
        default:
          break;
      }
    }
    if (has_position) t = (mode == BvhPositionMode::kReplaceOffset) ? p : Eigen::Vector3d(j.offset + p);
    const Eigen::Matrix3d r = LocalRotation(motion, static_cast<int>(i), frame);
    // world(child) = world(parent) * [R | t]:
    //   position = R_parent * t + p_parent,  orientation = R_parent * R.
    if (j.parent < 0) {
      pose.positions[i] = t;
      pose.orientations[i] = r;
    } else {
      pose.positions[i] = pose.orientations[j.parent] * t + pose.positions[j.parent];
      pose.orientations[i] = pose.orientations[j.parent] * r;
    }
  }
  return pose;
}

}  // namespace vidx
