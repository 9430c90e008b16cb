#include "recognizer/action_model.h"

#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "core/crc32.h"

namespace vidx {
namespace {

ActionModel MakeModel(const std::string& channels = "motion") {
  ActionModel model;
  EXPECT_TRUE(EnumFromName(channels, &model.options.feature.channels)) << channels;
  model.options.normalization.width_px = 4;
  model.options.normalization.height_px = 5;
  model.options.feature.alpha = 0.25;
  model.options.classifier.method = ClassifierKind::kMinimumAverageDistance;
  model.labels = {"bend", "jack"};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(-1, 1);
  const int n = model.options.FeatureDimension(), m = 3;
  model.eigenspace.mean = Eigen::VectorXf::NullaryExpr(n, [&] { return uniform(rng); });
  model.eigenspace.basis = Eigen::MatrixXf::NullaryExpr(n, m, [&] { return uniform(rng); });
  model.eigenspace.eigenvalues = Eigen::VectorXd(4);
  model.eigenspace.eigenvalues << 9, 4, 1, 0.5;
  for (int r = 0; r < 3; ++r) {
    ReferenceManifold reference;
    reference.label_index = r % 2;
    reference.group = "actor" + std::to_string(r);
    reference.source = "clip" + std::to_string(r) + ".jpg";
    reference.points = Eigen::MatrixXf::NullaryExpr(m, 5 + r, [&] { return uniform(rng); });
    reference.speed_h_s = r == 0 ? -1 : 0.25 * r;
    model.references.push_back(reference);
  }
  model.centroids = ComputeCentroidManifolds(model.references, 2);
  model.reject_distance = 2.25;
  return model;
}

TEST(ActionModelTest, RoundTrip) {
  const ActionModel model = MakeModel();
  const std::string bytes = SerializeActionModel(model);
  StatusOr<ActionModel> parsed = ParseActionModel(bytes);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->labels, model.labels);
  EXPECT_EQ(parsed->options.feature.alpha, 0.25);
  EXPECT_EQ(parsed->options.classifier.method, ClassifierKind::kMinimumAverageDistance);
  EXPECT_EQ(parsed->options.normalization.width_px, 4);
  EXPECT_EQ(parsed->eigenspace.mean, model.eigenspace.mean);
  EXPECT_EQ(parsed->eigenspace.basis, model.eigenspace.basis);
  EXPECT_EQ(parsed->eigenspace.eigenvalues, model.eigenspace.eigenvalues);
  ASSERT_EQ(parsed->references.size(), 3u);
  for (size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(parsed->references[r].label_index, model.references[r].label_index);
    EXPECT_EQ(parsed->references[r].group, model.references[r].group);
    EXPECT_EQ(parsed->references[r].source, model.references[r].source);
    EXPECT_EQ(parsed->references[r].points, model.references[r].points);
    EXPECT_EQ(parsed->references[r].speed_h_s, model.references[r].speed_h_s);
    EXPECT_EQ(parsed->reject_distance, 2.25);
  }
  ASSERT_EQ(parsed->centroids.size(), 2u);
  EXPECT_EQ(parsed->centroids[0], model.centroids[0]);
  // Serialisation is deterministic.
  EXPECT_EQ(SerializeActionModel(*parsed), bytes);
}

// The centroids are stored (version 3): a file whose stored centroids differ
// from what the references would give loads the stored ones, and a version 2
// file (the same bytes without the centroids) computes them.
TEST(ActionModelTest, CentroidsAreStoredAndVersion2FilesComputeThem) {
  ActionModel model = MakeModel();
  const std::string v3 = SerializeActionModel(model);
  ActionModel marked = model;
  marked.centroids[1](0, 0) += 1;
  StatusOr<ActionModel> stored = ParseActionModel(SerializeActionModel(marked));
  ASSERT_TRUE(stored.ok()) << stored.status().ToString();
  EXPECT_EQ(stored->centroids[1], marked.centroids[1]);

  size_t centroid_bytes = 4;
  for (const Eigen::MatrixXf& c : model.centroids) centroid_bytes += 4 + 4 * static_cast<size_t>(c.size());
  std::string v2 = v3.substr(0, v3.size() - centroid_bytes);
  const size_t header = 8 + 4 + 8 + 4;
  const uint64_t payload = v2.size() - header;
  const uint32_t crc = Crc32(v2.data() + header, payload);
  const uint32_t version = 2;
  std::memcpy(&v2[8], &version, 4);
  std::memcpy(&v2[12], &payload, 8);
  std::memcpy(&v2[20], &crc, 4);
  StatusOr<ActionModel> old = ParseActionModel(v2);
  ASSERT_TRUE(old.ok()) << old.status().ToString();
  ASSERT_EQ(old->centroids.size(), model.centroids.size());
  for (size_t i = 0; i < model.centroids.size(); ++i) EXPECT_EQ(old->centroids[i], model.centroids[i]);
  // Saved again, it is a version 3 file with the same centroids.
  EXPECT_EQ(SerializeActionModel(*old), v3);
}

// A model with flow channels has five values per pixel; its eigenspace must
// have that dimension, or the file is corrupt.
TEST(ActionModelTest, FlowChannelsRoundTripAndCheckTheDimension) {
  const ActionModel model = MakeModel("motion+flow");
  ASSERT_EQ(model.eigenspace.mean.size(), 4 * 5 * 5);
  StatusOr<ActionModel> parsed = ParseActionModel(SerializeActionModel(model));
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->options.feature.channels, FeatureChannels::kMotionFlow);
  EXPECT_EQ(parsed->eigenspace.basis, model.eigenspace.basis);
  // The same eigenspace under motion-only options has the wrong dimension.
  ActionModel mislabelled = model;
  mislabelled.options.feature.channels = FeatureChannels::kMotion;
  parsed = ParseActionModel(SerializeActionModel(mislabelled));
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.status().message().find("eigenspace size"), std::string::npos) << parsed.status().ToString();
}

TEST(ActionModelTest, RejectsTruncatedBuffers) {
  const std::string bytes = SerializeActionModel(MakeModel());
  for (size_t size : {size_t{0}, size_t{5}, size_t{12}, size_t{23}, size_t{24}, size_t{100}, bytes.size() - 1}) {
    StatusOr<ActionModel> parsed = ParseActionModel(bytes.substr(0, size));
    ASSERT_FALSE(parsed.ok()) << "size " << size;
    EXPECT_EQ(parsed.status().code(), Status::Code::kCorrupt) << parsed.status().ToString();
  }
  const StatusOr<ActionModel> cut = ParseActionModel(bytes.substr(0, 100));
  EXPECT_NE(cut.status().message().find("truncated"), std::string::npos) << cut.status().message();
}

TEST(ActionModelTest, RejectsCorruptAndIncompatibleBuffers) {
  const std::string bytes = SerializeActionModel(MakeModel());
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x20;
  StatusOr<ActionModel> parsed = ParseActionModel(flipped);
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.status().message().find("checksum"), std::string::npos);

  std::string magic = bytes;
  magic[0] = 'X';
  parsed = ParseActionModel(magic);
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.status().message().find("not a vidx action model"), std::string::npos);

  std::string version = bytes;
  version[8] = static_cast<char>(kActionModelFormatVersion + 1);
  parsed = ParseActionModel(version);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), Status::Code::kUnsupported);
  EXPECT_NE(parsed.status().message().find("format version " + std::to_string(kActionModelFormatVersion + 1)),
            std::string::npos);

  parsed = ParseActionModel(bytes + "extra");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), Status::Code::kCorrupt);
}

// The model file with one line of its options text taken out, as a model
// written before that option existed (lengths and checksum made good).
std::string WithoutOptionLine(std::string bytes, const std::string& line) {
  auto u32 = [&](size_t at) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(bytes[at + i]);
    return v;
  };
  auto put = [&](size_t at, uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
  };
  const size_t header = 8 + 4 + 8 + 4;
  const size_t at = bytes.find(line);
  if (at == std::string::npos) return "";
  bytes.erase(at, line.size());
  put(header, u32(header) - line.size(), 4);
  const size_t payload = bytes.size() - header;
  put(12, payload, 8);
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = header; i < bytes.size(); ++i) {
    crc ^= static_cast<uint8_t>(bytes[i]);
    for (int k = 0; k < 8; ++k) crc = (crc & 1) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  put(20, crc ^ 0xFFFFFFFFu, 4);
  return bytes;
}

// A model that does not list feature.flow_iterations predates it and was
// made with 3 Farneback iterations, whatever today's default is.
TEST(ActionModelTest, OptionsAModelDoesNotListKeepTheirOldValue) {
  ActionModel model = MakeModel("motion+flow");
  model.options.feature.flow_iterations = 2;
  const std::string bytes = SerializeActionModel(model);
  StatusOr<ActionModel> parsed = ParseActionModel(bytes);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->options.feature.flow_iterations, 2);
  const std::string old = WithoutOptionLine(bytes, "feature.flow_iterations=2\n");
  ASSERT_FALSE(old.empty());
  parsed = ParseActionModel(old);
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_EQ(parsed->options.feature.flow_iterations, 3);
  EXPECT_NE(RecognizerOptions().feature.flow_iterations, 3);
}

TEST(ActionModelTest, OptionsText) {
  RecognizerOptions options;
  options.eigenspace.frames_per_sample = 6;
  options.direction.mirror_leftward = false;
  const std::string text = OptionsToText(options);
  EXPECT_NE(text.find("eigenspace.frames_per_sample=6\n"), std::string::npos);
  RecognizerOptions parsed;
  ASSERT_TRUE(OptionsFromText(text, &parsed).ok());
  EXPECT_EQ(parsed.eigenspace.frames_per_sample, 6);
  EXPECT_FALSE(parsed.direction.mirror_leftward);
  EXPECT_EQ(OptionsFromText("feature.unknown=1\n", &parsed).code(), Status::Code::kUnsupported);
  EXPECT_EQ(OptionsFromText("feature.alpha=abc\n", &parsed).code(), Status::Code::kCorrupt);
}

TEST(ActionModelTest, OptionsTextWithWindowsLineEndsAndRawBytes) {
  RecognizerOptions parsed;
  Status crlf = OptionsFromText("feature.alpha=0.25\r\neigenspace.frames_per_sample=6\r\n", &parsed);
  ASSERT_TRUE(crlf.ok()) << crlf.message();
  EXPECT_DOUBLE_EQ(parsed.feature.alpha, 0.25);
  EXPECT_EQ(parsed.eigenspace.frames_per_sample, 6);
  Status raw = OptionsFromText("feature.alpha=\x1b[2J\xff\n", &parsed);
  ASSERT_EQ(raw.code(), Status::Code::kCorrupt);
  EXPECT_EQ(raw.message().find('\x1b'), std::string::npos) << raw.message();
  EXPECT_NE(raw.message().find("\\x1b"), std::string::npos) << raw.message();
}

}  // namespace
}  // namespace vidx
