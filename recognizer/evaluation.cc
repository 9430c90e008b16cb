#include "recognizer/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "core/enum_names.h"
#include "recognizer/eigenspace.h"
#include "recognizer/person_locator.h"

namespace vidx {
namespace {

Status CheckProtocol(const EvaluationProtocol& protocol) {
  if (protocol.name == "leave-one-group-out" || protocol.name == "leave-one-performer-out") {
    return Status::Ok();
  }
  return Status::InvalidArgument("unknown evaluation protocol '" + protocol.name +
                                 "' (expected leave-one-group-out or leave-one-performer-out)");
}

ClassifierReport EmptyReport(ClassifierKind kind, size_t num_labels) {
  ClassifierReport report;
  report.kind = kind;
  report.per_class_recall.assign(num_labels, 0.0);
  report.confusion.assign(num_labels, std::vector<int>(num_labels, 0));
  return report;
}

void Finish(EvaluationReport* report) {
  for (ClassifierReport& c : report->classifiers) {
    c.accuracy = c.clips > 0 ? static_cast<double>(c.correct) / c.clips : 0;
    c.top2_accuracy = c.clips > 0 ? static_cast<double>(c.correct_top2) / c.clips : 0;
    for (size_t t = 0; t < c.confusion.size(); ++t) {
      int total = 0;
      for (int count : c.confusion[t]) total += count;
      c.per_class_recall[t] = total > 0 ? static_cast<double>(c.confusion[t][t]) / total : 0;
    }
  }
}

// Runs every fold once and classifies its test clips with the first
// dimensions[k] eigenvectors, giving one report per entry of `dimensions`.
StatusOr<std::vector<EvaluationReport>> RunFolds(const std::vector<LabelledFeatures>& samples,
                                                 const RecognizerOptions& options, const EvaluationProtocol& protocol,
                                                 const std::vector<int>& dimensions) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_RETURN_IF_ERROR(CheckProtocol(protocol));
  std::set<std::string> label_set, group_set;
  for (const LabelledFeatures& sample : samples) {
    if (sample.label.empty()) return Status::InvalidArgument(sample.source + ": clip without a label");
    label_set.insert(sample.label);
    group_set.insert(sample.group);
  }
  if (group_set.size() < 2) {
    return Status::InvalidArgument("leave-one-group-out needs clips of at least two groups, got " +
                                   std::to_string(group_set.size()));
  }
  EvaluationReport base;
  base.protocol = protocol.name;
  base.labels.assign(label_set.begin(), label_set.end());
  base.groups.assign(group_set.begin(), group_set.end());
  std::map<std::string, int> label_index;
  for (size_t i = 0; i < base.labels.size(); ++i) label_index[base.labels[i]] = static_cast<int>(i);
  for (ClassifierKind kind : kAllClassifiers) {
    base.classifiers.push_back(EmptyReport(kind, base.labels.size()));
  }
  std::vector<EvaluationReport> reports(dimensions.size(), base);
  for (EvaluationReport& report : reports) report.eigenvectors = 1 << 30;

  for (const std::string& group : base.groups) {
    std::vector<LabelledFeatures> train;
    std::vector<const LabelledFeatures*> test;
    for (const LabelledFeatures& sample : samples) {
      if (sample.group == group)
        test.push_back(&sample);
      else
        train.push_back(sample);
    }
    VIDX_ASSIGN_OR_RETURN(ActionModel model, TrainFromFeatures(train, options));
    for (size_t d = 0; d < dimensions.size(); ++d) {
      const int m = std::min(dimensions[d], model.eigenspace.size());
      EvaluationReport& report = reports[d];
      report.eigenvectors = std::min(report.eigenvectors, m);
      report.variance_share += model.eigenspace.VarianceShare(m) / base.groups.size();
      const ActionRecognizer recognizer(model, m);
      for (size_t t = 0; t < test.size(); ++t) {
        ClipOutcome outcome{test[t]->source, group, test[t]->label, {}, {}};
        const int truth = label_index[test[t]->label];
        const Classification classification = recognizer.ClassifyFeatures(test[t]->features);
        for (size_t k = 0; k < report.classifiers.size(); ++k) {
          ClassifierReport& c = report.classifiers[k];
          const std::vector<RankedLabel>& ranked = classification.Ranked(c.kind);
          ++c.clips;
          const int predicted = label_index[ranked.front().label];
          ++c.confusion[truth][predicted];
          if (predicted == truth) ++c.correct;
          for (size_t r = 0; r < std::min<size_t>(2, ranked.size()); ++r) {
            if (ranked[r].label == test[t]->label) ++c.correct_top2;
          }
          outcome.predicted.push_back(ranked.front().label);
          outcome.distance.push_back(ranked.front().distance);
        }
        report.clips.push_back(std::move(outcome));
      }
    }
  }
  for (EvaluationReport& report : reports) Finish(&report);
  return reports;
}

void AppendRows(const std::string& parameter, const std::string& value, const EvaluationReport& report,
                std::vector<SweepRow>* rows) {
  for (const ClassifierReport& c : report.classifiers) {
    rows->push_back(
        {parameter, value, NameOf(c.kind), c.accuracy, c.top2_accuracy, report.eigenvectors, report.variance_share});
  }
}

bool ParseInt(const std::string& text, int* value) {
  std::istringstream s(text);
  s >> *value;
  return !s.fail() && s.eof();
}

bool ParseResolution(const std::string& text, int* width, int* height) {
  const size_t x = text.find('x');
  return x != std::string::npos && ParseInt(text.substr(0, x), width) && ParseInt(text.substr(x + 1), height);
}

}  // namespace

const ClassifierReport& EvaluationReport::For(ClassifierKind kind) const {
  for (const ClassifierReport& c : classifiers) {
    if (c.kind == kind) return c;
  }
  VIDX_CHECK(false) << "no report for classifier " << NameOf(kind);
  return classifiers.front();
}

StatusOr<EvaluationReport> EvaluateFeatures(const std::vector<LabelledFeatures>& samples,
                                            const RecognizerOptions& options, const EvaluationProtocol& protocol) {
  VIDX_ASSIGN_OR_RETURN(std::vector<EvaluationReport> reports,
                        RunFolds(samples, options, protocol, {options.eigenspace.eigenvectors}));
  return std::move(reports.front());
}

StatusOr<EvaluationReport> Evaluate(const std::vector<LabelledClip>& clips, const RecognizerOptions& options,
                                    const EvaluationProtocol& protocol) {
  VIDX_RETURN_IF_ERROR(CheckProtocol(protocol));
  VIDX_ASSIGN_OR_RETURN(std::vector<LabelledFeatures> samples, ComputeFeatures(clips, options));
  return EvaluateFeatures(samples, options, protocol);
}

std::string FormatEvaluationReport(const EvaluationReport& report) {
  std::ostringstream out;
  char line[256];
  out << "protocol " << report.protocol << ": " << report.groups.size() << " groups, " << report.labels.size()
      << " labels, " << (report.classifiers.empty() ? 0 : report.classifiers.front().clips)
      << " clips, m = " << report.eigenvectors << " (variance share " << report.variance_share << ")\n";
  for (const ClassifierReport& c : report.classifiers) {
    std::snprintf(line, sizeof(line), "%-4s accuracy %6.2f%% (%d/%d)  top-2 %6.2f%%\n", NameOf(c.kind),
                  100 * c.accuracy, c.correct, c.clips, 100 * c.top2_accuracy);
    out << line;
  }
  size_t width = 6;
  for (const std::string& label : report.labels) width = std::max(width, label.size() + 1);
  for (const ClassifierReport& c : report.classifiers) {
    out << "\n" << NameOf(c.kind) << " confusion (rows: true, columns: predicted)\n";
    out << std::string(width, ' ');
    for (const std::string& label : report.labels) {
      out << std::string(width - label.size(), ' ') << label;
    }
    out << "  recall\n";
    for (size_t t = 0; t < report.labels.size(); ++t) {
      out << report.labels[t] << std::string(width - report.labels[t].size(), ' ');
      for (int count : c.confusion[t]) {
        const std::string cell = std::to_string(count);
        out << std::string(width - cell.size(), ' ') << cell;
      }
      std::snprintf(line, sizeof(line), "  %6.2f%%\n", 100 * c.per_class_recall[t]);
      out << line;
    }
  }
  return out.str();
}

namespace {

// FROM=TO pairs of ModelScoreOptions::expect.
StatusOr<std::map<std::string, std::string>> ParseExpectations(const std::string& expect) {
  std::map<std::string, std::string> out;
  std::stringstream in(expect);
  std::string pair;
  while (std::getline(in, pair, ',')) {
    const auto trim = [](std::string v) {
      const size_t a = v.find_first_not_of(" \t"), b = v.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : v.substr(a, b - a + 1);
    };
    pair = trim(pair);
    if (pair.empty()) continue;
    const size_t eq = pair.find('=');
    if (eq == std::string::npos || trim(pair.substr(0, eq)).empty() || trim(pair.substr(eq + 1)).empty()) {
      return Status::InvalidArgument("expect: '" + pair + "' is not FROM=TO");
    }
    out[trim(pair.substr(0, eq))] = trim(pair.substr(eq + 1));
  }
  return out;
}

// The clip sampled down to about the model's rate (the indexer's rule), with
// the person's boxes (given, or located once on the whole clip, §4.3.2).
StatusOr<LabelledClip> SampledClip(const LabelledClip& clip, const ActionModel& model, double max_fps_ratio) {
  int step = 1;
  const double model_fps = model.options.fps;
  if (model_fps > 0 && clip.fps > max_fps_ratio * model_fps) {
    step = std::max(1, static_cast<int>(std::lround(clip.fps / model_fps)));
  }
  std::vector<BoxPx> boxes = clip.boxes;
  if (boxes.empty()) {
    LocatedPerson person = LocatePerson(clip.frames, model.options.locator);
    if (person.boxes.empty()) return Status::NotFound(clip.source + ": no moving person found");
    boxes = std::move(person.boxes);
  }
  LabelledClip out;
  out.label = clip.label;
  out.group = clip.group;
  out.source = clip.source;
  out.fps = clip.fps / step;
  for (size_t i = 0; i < clip.frames.size(); i += static_cast<size_t>(step)) {
    out.frames.push_back(clip.frames[i]);
    out.boxes.push_back(boxes[i]);
  }
  return out;
}

}  // namespace

StatusOr<ModelScoreReport> ScoreModel(const ActionModel& model, const std::vector<LabelledClip>& clips,
                                      const ModelScoreOptions& options) {
  VIDX_ASSIGN_OR_RETURN(const auto expect, ParseExpectations(options.expect));
  if (!(options.window_s > 0) || !(options.stride_s > 0)) {
    return Status::InvalidArgument("window_s and stride_s must be > 0");
  }
  ClassifierKind kind = model.options.classifier.method;
  if (!options.classifier.empty()) {
    bool known = false;
    for (ClassifierKind k : {ClassifierKind::kMinimumDistance, ClassifierKind::kMinimumAverageDistance,
                             ClassifierKind::kMinimumDistanceToAverage}) {
      if (options.classifier == NameOf(k)) kind = k, known = true;
    }
    if (!known) return Status::InvalidArgument("classifier must be md, mad or mda, not '" + options.classifier + "'");
  }
  const auto best = [kind](const Classification& c) {
    const std::vector<RankedLabel>& ranked = c.Ranked(kind);
    return ranked.empty() ? std::string() : ranked.front().label;
  };
  const ActionRecognizer recognizer(model);
  std::map<std::string, LabelScore> by_label;
  ModelScoreReport report;
  for (const LabelledClip& original : clips) {
    VIDX_ASSIGN_OR_RETURN(const LabelledClip clip, SampledClip(original, model, options.max_fps_ratio));
    LabelScore& score = by_label[clip.label];
    score.label = clip.label;
    const auto it = expect.find(clip.label);
    score.expected = it != expect.end() ? it->second : clip.label;
    if (std::find(model.labels.begin(), model.labels.end(), score.expected) == model.labels.end()) score.expected = "";
    VIDX_ASSIGN_OR_RETURN(const Classification whole, recognizer.Classify(clip));
    ++score.clips;
    score.clips_correct += best(whole) == score.expected;
    ++score.clip_predictions[best(whole)];
    const int window = std::max(2, static_cast<int>(std::lround(options.window_s * clip.fps)));
    const int stride = std::max(1, static_cast<int>(std::lround(options.stride_s * clip.fps)));
    for (size_t first = 0; first + window <= clip.frames.size(); first += static_cast<size_t>(stride)) {
      LabelledClip w;
      w.label = clip.label;
      w.fps = clip.fps;
      w.source = clip.source;
      w.frames.assign(clip.frames.begin() + first, clip.frames.begin() + first + window);
      w.boxes.assign(clip.boxes.begin() + first, clip.boxes.begin() + first + window);
      StatusOr<Classification> c = recognizer.Classify(w);
      if (!c.ok()) return c.status().WithContext(clip.source + " window at frame " + std::to_string(first));
      ++score.windows;
      score.windows_correct += best(*c) == score.expected;
      ++score.window_predictions[best(*c)];
    }
  }
  for (auto& [label, score] : by_label) {
    report.clips += score.clips;
    report.clips_correct += score.clips_correct;
    report.windows += score.windows;
    report.windows_correct += score.windows_correct;
    report.labels.push_back(std::move(score));
  }
  return report;
}

std::string FormatModelScoreReport(const ModelScoreReport& report) {
  std::ostringstream out;
  char line[256];
  const auto share = [](int k, int n) { return n > 0 ? 100.0 * k / n : 0.0; };
  out << "label -> expected: clips right, windows right; best labels of the windows\n";
  for (const LabelScore& s : report.labels) {
    std::snprintf(line, sizeof(line), "%-22s -> %-20s clips %3d/%-3d %6.1f%%  windows %4d/%-4d %6.1f%% ",
                  s.label.c_str(), s.expected.empty() ? "(unknown to model)" : s.expected.c_str(), s.clips_correct,
                  s.clips, share(s.clips_correct, s.clips), s.windows_correct, s.windows,
                  share(s.windows_correct, s.windows));
    out << line;
    for (const auto& [label, n] : s.window_predictions) out << " " << label << ":" << n;
    out << "\n";
  }
  std::snprintf(line, sizeof(line), "all: clips %d/%d %.1f%%, windows %d/%d %.1f%%\n", report.clips_correct,
                report.clips, share(report.clips_correct, report.clips), report.windows_correct, report.windows,
                share(report.windows_correct, report.windows));
  out << line;
  return out.str();
}

StatusOr<SweepParameter> ParseSweepParameter(const std::string& name) {
  if (name == "m") return SweepParameter::kEigenvectors;
  if (name == "L") return SweepParameter::kFramesPerSample;
  if (name == "resolution") return SweepParameter::kResolution;
  return Status::InvalidArgument("unknown sweep parameter '" + name + "' (expected m, L or resolution)");
}

const char* SweepParameterName(SweepParameter parameter) {
  static constexpr EnumName<SweepParameter> kNames[] = {{SweepParameter::kEigenvectors, "m"},
                                                        {SweepParameter::kFramesPerSample, "L"},
                                                        {SweepParameter::kResolution, "resolution"}};
  return NameIn(kNames, parameter, "unknown");
}

std::vector<std::string> DefaultSweepValues(SweepParameter parameter) {
  std::vector<std::string> values;
  switch (parameter) {
    case SweepParameter::kEigenvectors:
      values = {"1", "2", "3", "4", "5", "6", "8", "10", "12", "14", "17", "20", "25", "30", "40", "50"};
      break;
    case SweepParameter::kFramesPerSample:
      values = {"1", "2", "3", "4", "6", "12", "18", "24"};
      break;
    case SweepParameter::kResolution:
      values = {"5x6", "10x12", "15x19", "20x25", "25x31", "30x37", "40x50", "50x62"};
      break;
  }
  return values;
}

StatusOr<std::vector<SweepRow>> SweepFeatures(const std::vector<LabelledFeatures>& samples,
                                              const RecognizerOptions& options, const EvaluationProtocol& protocol,
                                              SweepParameter parameter, const std::vector<std::string>& values) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_RETURN_IF_ERROR(CheckProtocol(protocol));
  if (values.empty()) return Status::InvalidArgument("sweep without values");
  const std::string name = SweepParameterName(parameter);
  std::vector<SweepRow> rows;
  if (parameter == SweepParameter::kEigenvectors) {
    std::vector<int> dimensions;
    for (const std::string& value : values) {
      int m = 0;
      if (!ParseInt(value, &m) || m < 1) {
        return Status::InvalidArgument("sweep m: bad value '" + value + "'");
      }
      dimensions.push_back(m);
    }
    // One training per fold with the largest m; smaller m use its leading
    // eigenvectors (the projections' leading coordinates).
    RecognizerOptions widest = options;
    widest.eigenspace.eigenvectors = *std::max_element(dimensions.begin(), dimensions.end());
    VIDX_ASSIGN_OR_RETURN(std::vector<EvaluationReport> reports, RunFolds(samples, widest, protocol, dimensions));
    for (size_t k = 0; k < values.size(); ++k) AppendRows(name, values[k], reports[k], &rows);
    return rows;
  }
  if (parameter == SweepParameter::kFramesPerSample) {
    for (const std::string& value : values) {
      RecognizerOptions changed = options;
      if (!ParseInt(value, &changed.eigenspace.frames_per_sample) || changed.eigenspace.frames_per_sample < 1) {
        return Status::InvalidArgument("sweep L: bad value '" + value + "'");
      }
      VIDX_ASSIGN_OR_RETURN(EvaluationReport report, EvaluateFeatures(samples, changed, protocol));
      AppendRows(name, value, report, &rows);
    }
    return rows;
  }
  return Status::InvalidArgument("a resolution sweep recomputes features: pass the clips to Sweep");
}

StatusOr<std::vector<SweepRow>> Sweep(const std::vector<LabelledClip>& clips, const RecognizerOptions& options,
                                      const EvaluationProtocol& protocol, SweepParameter parameter,
                                      const std::vector<std::string>& values) {
  VIDX_RETURN_IF_ERROR(options.Validate());
  VIDX_RETURN_IF_ERROR(CheckProtocol(protocol));
  if (values.empty()) return Status::InvalidArgument("sweep without values");
  if (parameter != SweepParameter::kResolution) {
    // Features do not depend on m or L: compute them once.
    VIDX_ASSIGN_OR_RETURN(std::vector<LabelledFeatures> samples, ComputeFeatures(clips, options));
    return SweepFeatures(samples, options, protocol, parameter, values);
  }
  std::vector<SweepRow> rows;
  for (const std::string& value : values) {
    RecognizerOptions changed = options;
    if (!ParseResolution(value, &changed.normalization.width_px, &changed.normalization.height_px)) {
      return Status::InvalidArgument("sweep resolution: bad value '" + value + "' (expected WxH, e.g. 25x31)");
    }
    VIDX_RETURN_IF_ERROR(changed.Validate());
    VIDX_ASSIGN_OR_RETURN(EvaluationReport report, Evaluate(clips, changed, protocol));
    AppendRows(SweepParameterName(parameter), value, report, &rows);
  }
  return rows;
}

std::string SweepRowsToCsv(const std::vector<SweepRow>& rows) {
  std::ostringstream out;
  out << "parameter,value,classifier,accuracy,top2_accuracy,eigenvectors,variance_share\n";
  for (const SweepRow& row : rows) {
    out << row.parameter << "," << row.value << "," << row.classifier << "," << row.accuracy << "," << row.top2_accuracy
        << "," << row.eigenvectors << "," << row.variance_share << "\n";
  }
  return out.str();
}

}  // namespace vidx
