#include "recognizer/action_model.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "core/crc32.h"
#include "core/files.h"
#include "core/limits.h"
#include "core/options.h"

namespace vidx {
namespace {

constexpr char kMagic[8] = {'V', 'I', 'D', 'X', 'A', 'C', 'T', 'M'};
constexpr size_t kHeaderBytes = 8 + 4 + 8 + 4;

class Writer {
 public:
  void U32(uint32_t v) { Bytes(v, 4); }
  void U64(uint64_t v) { Bytes(v, 8); }
  void F32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    U32(bits);
  }
  void F64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    U64(bits);
  }
  void String(const std::string& s) {
    U32(static_cast<uint32_t>(s.size()));
    out_ += s;
  }
  void Floats(const float* data, size_t count) {
    for (size_t i = 0; i < count; ++i) F32(data[i]);
  }
  std::string& out() { return out_; }

 private:
  void Bytes(uint64_t v, int count) {
    for (int i = 0; i < count; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  std::string out_;
};

// Bounds-checked reader; every failure names the field being read.
class Reader {
 public:
  Reader(const char* data, size_t size) : data_(data), size_(size) {}
  Status U32(const char* what, uint32_t* v) {
    uint64_t x;
    VIDX_RETURN_IF_ERROR(Bytes(what, 4, &x));
    *v = static_cast<uint32_t>(x);
    return Status::Ok();
  }
  Status U64(const char* what, uint64_t* v) { return Bytes(what, 8, v); }
  Status F64(const char* what, double* v) {
    uint64_t bits;
    VIDX_RETURN_IF_ERROR(Bytes(what, 8, &bits));
    std::memcpy(v, &bits, 8);
    return Status::Ok();
  }
  Status String(const char* what, std::string* s) {
    uint32_t length;
    VIDX_RETURN_IF_ERROR(U32(what, &length));
    VIDX_RETURN_IF_ERROR(Need(what, length));
    s->assign(data_ + pos_, length);
    pos_ += length;
    return Status::Ok();
  }
  Status Floats(const char* what, size_t count, float* out) {
    if (count > (size_ - pos_) / 4) return Short(what);
    for (size_t i = 0; i < count; ++i) {
      uint32_t bits = 0;
      for (int b = 0; b < 4; ++b) {
        bits |= static_cast<uint32_t>(static_cast<uint8_t>(data_[pos_ + b])) << (8 * b);
      }
      pos_ += 4;
      std::memcpy(&out[i], &bits, 4);
      if (!std::isfinite(out[i])) {
        return Status::Corrupt(std::string("action model: non-finite value in ") + what);
      }
    }
    return Status::Ok();
  }
  bool AtEnd() const { return pos_ == size_; }
  size_t remaining() const { return size_ - pos_; }

 private:
  Status Need(const char* what, size_t count) { return count <= size_ - pos_ ? Status::Ok() : Short(what); }
  Status Short(const char* what) { return Status::Corrupt(std::string("action model: content ends inside ") + what); }
  Status Bytes(const char* what, int count, uint64_t* v) {
    VIDX_RETURN_IF_ERROR(Need(what, count));
    uint64_t x = 0;
    for (int i = 0; i < count; ++i) {
      x |= static_cast<uint64_t>(static_cast<uint8_t>(data_[pos_ + i])) << (8 * i);
    }
    pos_ += count;
    *v = x;
    return Status::Ok();
  }
  const char* data_;
  size_t size_;
  size_t pos_ = 0;
};

std::string FormatValue(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
std::string FormatValue(int v) { return std::to_string(v); }
std::string FormatValue(bool v) { return v ? "true" : "false"; }
std::string FormatValue(const std::string& v) { return v; }
template <typename E, typename = std::enable_if_t<kHasEnumNames<E>>>
std::string FormatValue(E v) {
  return NameOf(v);
}

bool ParseValue(const std::string& text, double* v) {
  std::istringstream s(text);
  s >> *v;
  return !s.fail() && s.eof();
}
bool ParseValue(const std::string& text, int* v) {
  std::istringstream s(text);
  s >> *v;
  return !s.fail() && s.eof();
}
bool ParseValue(const std::string& text, bool* v) {
  if (text == "true")
    *v = true;
  else if (text == "false")
    *v = false;
  else
    return false;
  return true;
}
bool ParseValue(const std::string& text, std::string* v) {
  *v = text;
  return true;
}
template <typename E, typename = std::enable_if_t<kHasEnumNames<E>>>
bool ParseValue(const std::string& text, E* v) {
  return EnumFromName(text, v);
}

}  // namespace

std::string OptionsToText(const RecognizerOptions& options) {
  RecognizerOptions copy = options;
  std::string text;
  ForEachOption(copy, [&](const std::string& name, const auto& value, const char*) {
    text += name + "=" + FormatValue(value) + "\n";
  });
  return text;
}

Status OptionsFromText(const std::string& text, RecognizerOptions* options) {
  std::map<std::string, std::string> values;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // A Windows line end.
    if (line.empty()) continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos) {
      return Status::Corrupt("action model: options line without '=': '" + Printable(line) + "'");
    }
    values[line.substr(0, eq)] = line.substr(eq + 1);
  }
  Status status;
  ForEachOption(*options, [&](const std::string& name, auto& value, const char*) {
    auto it = values.find(name);
    if (it == values.end()) return;
    if (status.ok() && !ParseValue(it->second, &value)) {
      status = Status::Corrupt("action model: option " + name + " has bad value '" + Printable(it->second) + "'");
    }
    values.erase(it);
  });
  VIDX_RETURN_IF_ERROR(status);
  if (!values.empty()) {
    return Status::Unsupported("action model: option '" + Printable(values.begin()->first) +
                               "' is unknown to this build of vidx; the model was made by a "
                               "newer version, upgrade vidx or retrain the model");
  }
  return Status::Ok();
}

std::string SerializeActionModel(const ActionModel& model) {
  const Eigenspace& space = model.eigenspace;
  Writer payload;
  payload.String(OptionsToText(model.options));
  payload.U32(static_cast<uint32_t>(model.labels.size()));
  for (const std::string& label : model.labels) payload.String(label);
  const size_t n = static_cast<size_t>(space.mean.size());
  const size_t m = static_cast<size_t>(space.basis.cols());
  payload.U32(static_cast<uint32_t>(n));
  payload.U32(static_cast<uint32_t>(m));
  payload.Floats(space.mean.data(), n);
  payload.Floats(space.basis.data(), n * m);  // Column-major.
  payload.U32(static_cast<uint32_t>(space.eigenvalues.size()));
  for (Eigen::Index i = 0; i < space.eigenvalues.size(); ++i) payload.F64(space.eigenvalues[i]);
  payload.U32(static_cast<uint32_t>(model.references.size()));
  for (const ReferenceManifold& reference : model.references) {
    payload.U32(static_cast<uint32_t>(reference.label_index));
    payload.String(reference.group);
    payload.String(reference.source);
    payload.U32(static_cast<uint32_t>(reference.points.cols()));
    payload.Floats(reference.points.data(), static_cast<size_t>(reference.points.size()));
    payload.F64(reference.speed_h_s);
  }
  payload.F64(model.reject_distance);
  const std::vector<Eigen::MatrixXf> computed =
      model.centroids.empty() ? ComputeCentroidManifolds(model.references, static_cast<int>(model.labels.size()),
                                                         model.options.classifier.mda_centroid)
                              : std::vector<Eigen::MatrixXf>();
  const std::vector<Eigen::MatrixXf>& centroids = model.centroids.empty() ? computed : model.centroids;
  payload.U32(static_cast<uint32_t>(centroids.size()));
  for (const Eigen::MatrixXf& centroid : centroids) {
    payload.U32(static_cast<uint32_t>(centroid.cols()));
    payload.Floats(centroid.data(), static_cast<size_t>(centroid.size()));
  }

  Writer header;
  header.out().append(kMagic, sizeof(kMagic));
  header.U32(kActionModelFormatVersion);
  header.U64(payload.out().size());
  header.U32(Crc32(payload.out().data(), payload.out().size()));
  return header.out() + payload.out();
}

namespace {

// Checks the header (magic, version, payload size, checksum) and returns the
// format version; `payload` gets the bytes after the header.
StatusOr<uint32_t> CheckHeader(const std::string& bytes, const char** payload, size_t* payload_bytes) {
  if (bytes.size() < sizeof(kMagic) && !bytes.empty() && std::memcmp(bytes.data(), kMagic, bytes.size()) == 0) {
    return Status::Corrupt("action model is truncated: " + std::to_string(bytes.size()) + " bytes, shorter than its " +
                           std::to_string(kHeaderBytes) + "-byte header");
  }
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return Status::Corrupt("not a vidx action model (the file does not start with VIDXACTM)");
  }
  if (bytes.size() < kHeaderBytes) {
    return Status::Corrupt("action model is truncated: " + std::to_string(bytes.size()) + " bytes, shorter than its " +
                           std::to_string(kHeaderBytes) + "-byte header");
  }
  Reader header(bytes.data() + sizeof(kMagic), kHeaderBytes - sizeof(kMagic));
  uint32_t version = 0, crc = 0;
  uint64_t payload_size = 0;
  VIDX_RETURN_IF_ERROR(header.U32("format version", &version));
  VIDX_RETURN_IF_ERROR(header.U64("payload size", &payload_size));
  VIDX_RETURN_IF_ERROR(header.U32("checksum", &crc));
  if (version < 1 || version > kActionModelFormatVersion) {
    return Status::Unsupported("action model format version " + std::to_string(version) +
                               " is not supported by this build (it reads versions 1 to " +
                               std::to_string(kActionModelFormatVersion) +
                               "); retrain the model with this vidx or use a matching version");
  }
  const size_t available = bytes.size() - kHeaderBytes;
  if (payload_size != available) {
    return Status::Corrupt("action model is " + std::string(payload_size > available ? "truncated" : "corrupt") +
                           ": header announces " + std::to_string(payload_size) + " payload bytes, found " +
                           std::to_string(available));
  }
  const char* data = bytes.data() + kHeaderBytes;
  if (Crc32(data, available) != crc) {
    return Status::Corrupt("action model is corrupt: checksum mismatch");
  }
  *payload = data;
  *payload_bytes = available;
  return version;
}

// The options (validated) and the labels.
Status ReadOptionsAndLabels(Reader& in, ActionModel* model) {
  std::string options_text;
  VIDX_RETURN_IF_ERROR(in.String("options", &options_text));
  // Options a model does not list keep the value every model had before the
  // option existed, not today's default.
  model->options.feature.flow_iterations = 3;
  VIDX_RETURN_IF_ERROR(OptionsFromText(options_text, &model->options));
  Status valid = model->options.Validate();
  if (!valid.ok()) return Status::Corrupt("action model has invalid options: " + valid.message());
  uint32_t num_labels = 0;
  VIDX_RETURN_IF_ERROR(in.U32("label count", &num_labels));
  if (num_labels == 0 || num_labels > in.remaining() / 4) {
    return Status::Corrupt("action model: bad label count " + std::to_string(num_labels));
  }
  model->labels.resize(num_labels);
  for (std::string& label : model->labels) VIDX_RETURN_IF_ERROR(in.String("label", &label));
  return Status::Ok();
}

// The eigenspace: mean, m eigenvectors of the options' feature dimension, eigenvalues.
Status ReadEigenspace(Reader& in, ActionModel* model) {
  uint32_t n = 0, m = 0;
  VIDX_RETURN_IF_ERROR(in.U32("feature dimension", &n));
  VIDX_RETURN_IF_ERROR(in.U32("eigenvector count", &m));
  const uint64_t expected_n = static_cast<uint64_t>(model->options.FeatureDimension());
  if (n != expected_n || m == 0 || m > n || static_cast<uint64_t>(n) * (m + 1) > in.remaining() / 4) {
    return Status::Corrupt("action model: bad eigenspace size n=" + std::to_string(n) + ", m=" + std::to_string(m));
  }
  Eigenspace& space = model->eigenspace;
  space.mean.resize(n);
  space.basis.resize(n, m);
  VIDX_RETURN_IF_ERROR(in.Floats("mean", n, space.mean.data()));
  VIDX_RETURN_IF_ERROR(in.Floats("eigenvectors", static_cast<size_t>(n) * m, space.basis.data()));
  uint32_t num_values = 0;
  VIDX_RETURN_IF_ERROR(in.U32("eigenvalue count", &num_values));
  if (num_values < m || num_values > in.remaining() / 8) {
    return Status::Corrupt("action model: bad eigenvalue count " + std::to_string(num_values));
  }
  space.eigenvalues.resize(num_values);
  for (uint32_t i = 0; i < num_values; ++i) {
    VIDX_RETURN_IF_ERROR(in.F64("eigenvalues", &space.eigenvalues[i]));
  }
  return Status::Ok();
}

// The reference manifolds (with their speeds from version 2) and the
// recommended rejection distance.
Status ReadReferences(Reader& in, uint32_t version, ActionModel* model) {
  const uint32_t num_labels = static_cast<uint32_t>(model->labels.size());
  const uint32_t m = static_cast<uint32_t>(model->eigenspace.basis.cols());
  uint32_t num_references = 0;
  VIDX_RETURN_IF_ERROR(in.U32("reference count", &num_references));
  if (num_references == 0 || num_references > in.remaining() / 16) {
    return Status::Corrupt("action model: bad reference count " + std::to_string(num_references));
  }
  model->references.resize(num_references);
  for (ReferenceManifold& reference : model->references) {
    uint32_t label = 0, length = 0;
    VIDX_RETURN_IF_ERROR(in.U32("reference label", &label));
    if (label >= num_labels) {
      return Status::Corrupt("action model: reference label index " + std::to_string(label) + " out of range");
    }
    reference.label_index = static_cast<int>(label);
    VIDX_RETURN_IF_ERROR(in.String("reference group", &reference.group));
    VIDX_RETURN_IF_ERROR(in.String("reference source", &reference.source));
    VIDX_RETURN_IF_ERROR(in.U32("reference length", &length));
    if (length == 0 || static_cast<uint64_t>(length) * m > in.remaining() / 4) {
      return Status::Corrupt("action model: bad reference length " + std::to_string(length));
    }
    reference.points.resize(m, length);
    VIDX_RETURN_IF_ERROR(in.Floats("reference manifold", static_cast<size_t>(m) * length, reference.points.data()));
    if (version >= 2) VIDX_RETURN_IF_ERROR(in.F64("reference speed", &reference.speed_h_s));
  }
  if (version >= 2) {
    VIDX_RETURN_IF_ERROR(in.F64("recommended rejection distance", &model->reject_distance));
    if (!(model->reject_distance >= 0 && model->reject_distance <= 4)) {
      return Status::Corrupt("action model: rejection distance out of [0, 4]");
    }
  }
  return Status::Ok();
}

// The MDA centroids of a version 3 file: one per label, each m x T.
Status ReadCentroids(Reader& in, ActionModel* model) {
  const uint32_t m = static_cast<uint32_t>(model->eigenspace.basis.cols());
  uint32_t count = 0;
  VIDX_RETURN_IF_ERROR(in.U32("centroid count", &count));
  if (count != model->labels.size()) {
    return Status::Corrupt("action model: " + std::to_string(count) + " MDA centroids for " +
                           std::to_string(model->labels.size()) + " labels");
  }
  model->centroids.resize(count);
  for (Eigen::MatrixXf& centroid : model->centroids) {
    uint32_t length = 0;
    VIDX_RETURN_IF_ERROR(in.U32("centroid length", &length));
    if (static_cast<uint64_t>(length) * m > in.remaining() / 4) {
      return Status::Corrupt("action model: bad centroid length " + std::to_string(length));
    }
    centroid.resize(m, length);
    VIDX_RETURN_IF_ERROR(in.Floats("centroid manifold", static_cast<size_t>(m) * length, centroid.data()));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<ActionModel> ParseActionModel(const std::string& bytes) {
  const char* data = nullptr;
  size_t available = 0;
  VIDX_ASSIGN_OR_RETURN(const uint32_t version, CheckHeader(bytes, &data, &available));
  Reader in(data, available);
  ActionModel model;
  VIDX_RETURN_IF_ERROR(ReadOptionsAndLabels(in, &model));
  VIDX_RETURN_IF_ERROR(ReadEigenspace(in, &model));
  VIDX_RETURN_IF_ERROR(ReadReferences(in, version, &model));
  if (version >= 3) {
    VIDX_RETURN_IF_ERROR(ReadCentroids(in, &model));
  } else {
    model.centroids = ComputeCentroidManifolds(model.references, static_cast<int>(model.labels.size()),
                                               model.options.classifier.mda_centroid);
  }
  if (!in.AtEnd()) {
    return Status::Corrupt("action model: " + std::to_string(in.remaining()) + " unexpected bytes after the " +
                           (version >= 3 ? "MDA centroids" : "reference manifolds"));
  }
  return model;
}

StatusOr<ActionModel> ReadActionModelFile(const std::string& path) {
  VIDX_ASSIGN_OR_RETURN(const std::string bytes, ReadTextFile(path, "model file", kMaxModelFileBytes));
  auto model = ParseActionModel(bytes);
  if (!model.ok()) return model.status().WithContext(path);
  return model;
}

}  // namespace vidx
