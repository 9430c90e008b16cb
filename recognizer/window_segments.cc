#include "recognizer/window_segments.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace vidx {

namespace {

// LabelStillSpans on the windows [begin, end) of one still span.
void LabelStillWindows(const Track& track, const SegmenterOptions& options, size_t begin, size_t end,
                       std::vector<WindowResult>* windows) {
  std::vector<WindowResult>& w = *windows;
  if (begin >= end) return;
  auto centre_ms = [&](size_t k) {
    const int point =
        std::clamp((w[k].first_point + w[k].last_point) / 2, 0, static_cast<int>(track.points.size()) - 1);
    return track.points[point].timestamp_ms;
  };
  // The time windows [a, b) own, as in SegmentsFromWindows: up to the
  // midpoints with their neighbours, from the track's start or to its end.
  auto owned_ms = [&](size_t a, size_t b) {
    if (a >= b) return 0.0;
    const double from = a == 0 ? track.points.front().timestamp_ms : 0.5 * (centre_ms(a - 1) + centre_ms(a));
    const double to = b == w.size() ? track.points.back().timestamp_ms : 0.5 * (centre_ms(b - 1) + centre_ms(b));
    return to - from;
  };
  const double min_ms = 1000.0 * options.still_min_s;
  if (owned_ms(begin, end) < min_ms) return;  // Too short to be judged as a whole.
  // A long run of standing windows beside a long part that is not (a person
  // who stands, then waves) is two actions: the run stays standing and each
  // side is judged on its own.
  size_t run_begin = begin, run_end = begin;
  for (size_t k = begin; k < end;) {
    if (w[k].label != kStandingLabel) {
      ++k;
      continue;
    }
    size_t e = k;
    while (e < end && w[e].label == kStandingLabel) ++e;
    if (e - k > run_end - run_begin) run_begin = k, run_end = e;
    k = e;
  }
  if (owned_ms(run_begin, run_end) >= min_ms &&
      (owned_ms(begin, run_begin) >= min_ms || owned_ms(run_end, end) >= min_ms)) {
    LabelStillWindows(track, options, begin, run_begin, windows);
    LabelStillWindows(track, options, run_end, end, windows);
    return;
  }
  int standing = 0;
  std::map<std::string, std::pair<int, double>> votes;  // Label -> (windows, sum of scores).
  for (size_t k = begin; k < end; ++k) {
    if (w[k].label == kStandingLabel) {
      ++standing;
    } else {
      auto& v = votes[w[k].label];
      ++v.first;
      v.second += w[k].score;
    }
  }
  const int count = static_cast<int>(end - begin);
  std::string label = kStandingLabel;
  int agree = standing;
  if (standing < options.still_standing_share * count) {
    std::pair<int, double> best{-1, 0.0};
    for (const auto& [l, v] : votes) {
      if (v.first > best.first || (v.first == best.first && v.second > best.second)) {
        best = v;
        label = l;
      }
    }
    agree = best.first;
  }
  // The span's windows agree now; their score is the share that did before.
  for (size_t k = begin; k < end; ++k) {
    w[k].label = label;
    w[k].score = static_cast<double>(agree) / count;
  }
}

}  // namespace

void LabelStillSpans(const Track& track, const std::vector<StillSpan>& spans, const SegmenterOptions& options,
                     std::vector<WindowResult>* windows) {
  std::vector<WindowResult>& w = *windows;
  auto centre = [&](size_t k) { return (w[k].first_point + w[k].last_point) / 2; };
  size_t begin = 0;
  for (const StillSpan& span : spans) {
    while (begin < w.size() && centre(begin) < span.first_point) ++begin;
    size_t end = begin;
    while (end < w.size() && centre(end) <= span.last_point) ++end;
    LabelStillWindows(track, options, begin, end, windows);
    begin = end;
  }
}

namespace {

// Hysteresis: a new label takes over only after `h` consecutive windows of it.
std::vector<std::string> SmoothLabels(const std::vector<WindowResult>& windows, int h) {
  const int n = static_cast<int>(windows.size());
  auto stable_from = [&](int i) {
    int run = 0;
    while (i + run < n && run < h && windows[i + run].label == windows[i].label) ++run;
    return run >= h || i + run == n;
  };
  std::vector<std::string> label(n);
  std::string current = windows[0].label;
  for (int i = 0; i < n; ++i) {
    if (stable_from(i)) {
      current = windows[i].label;
      break;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (windows[i].label != current && stable_from(i)) current = windows[i].label;
    label[i] = current;
  }
  return label;
}

// A run of windows of one (smoothed) label and the points they own.
struct Piece {
  std::string label;
  int first_point = 0;
  int last_point = 0;
  std::vector<int> windows;
};

// Each window owns the points up to the midpoints with its neighbours'
// centres (the first and last reach the track's ends); runs of one label merge.
std::vector<Piece> OwnedPieces(const std::vector<WindowResult>& windows, const std::vector<std::string>& label,
                               int last_point) {
  const int n = static_cast<int>(windows.size());
  std::vector<Piece> pieces;
  for (int i = 0; i < n; ++i) {
    const double centre = 0.5 * (windows[i].first_point + windows[i].last_point);
    int begin = 0, end = last_point;
    if (i > 0) {
      const double previous = 0.5 * (windows[i - 1].first_point + windows[i - 1].last_point);
      begin = static_cast<int>(std::floor(0.5 * (previous + centre))) + 1;
    }
    if (i + 1 < n) {
      const double next = 0.5 * (windows[i + 1].first_point + windows[i + 1].last_point);
      end = static_cast<int>(std::floor(0.5 * (centre + next)));
    }
    begin = std::clamp(begin, 0, last_point);
    end = std::clamp(end, begin, last_point);
    if (!pieces.empty() && pieces.back().label == label[i]) {
      pieces.back().last_point = end;
      pieces.back().windows.push_back(i);
    } else {
      pieces.push_back(Piece{label[i], begin, end, {i}});
    }
  }
  return pieces;
}

// The mean score of the piece's windows that had the piece's label.
double MeanScore(const std::vector<WindowResult>& windows, const Piece& p) {
  double sum = 0;
  int count = 0;
  for (int w : p.windows) {
    if (windows[w].label != p.label) continue;
    sum += windows[w].score;
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

// Neighbouring pieces of one label merge.
void MergeEqualNeighbours(std::vector<Piece>* pieces) {
  std::vector<Piece>& p = *pieces;
  for (size_t i = 1; i < p.size();) {
    if (p[i].label == p[i - 1].label) {
      p[i - 1].last_point = p[i].last_point;
      p[i - 1].windows.insert(p[i - 1].windows.end(), p[i].windows.begin(), p[i].windows.end());
      p.erase(p.begin() + i);
    } else {
      ++i;
    }
  }
}

// Minimum duration: the shortest piece under min_segment_s joins its
// neighbour with the higher mean score, until none is left (or one piece).
void AbsorbShortPieces(const Track& track, const std::vector<WindowResult>& windows, double min_segment_s,
                       std::vector<Piece>* pieces_in) {
  std::vector<Piece>& pieces = *pieces_in;
  auto duration_s = [&](const Piece& p) {
    return (track.points[p.last_point].timestamp_ms - track.points[p.first_point].timestamp_ms) / 1000.0;
  };
  while (pieces.size() > 1) {
    int shortest = -1;
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
      if (duration_s(pieces[i]) >= min_segment_s) continue;
      if (shortest < 0 || duration_s(pieces[i]) < duration_s(pieces[shortest])) shortest = i;
    }
    if (shortest < 0) break;
    int into;
    if (shortest == 0) {
      into = 1;
    } else if (shortest + 1 == static_cast<int>(pieces.size())) {
      into = shortest - 1;
    } else {
      into = MeanScore(windows, pieces[shortest - 1]) >= MeanScore(windows, pieces[shortest + 1]) ? shortest - 1
                                                                                                  : shortest + 1;
    }
    Piece& target = pieces[into];
    const Piece& gone = pieces[shortest];
    target.first_point = std::min(target.first_point, gone.first_point);
    target.last_point = std::max(target.last_point, gone.last_point);
    target.windows.insert(target.windows.end(), gone.windows.begin(), gone.windows.end());
    std::sort(target.windows.begin(), target.windows.end());
    pieces.erase(pieces.begin() + shortest);
    MergeEqualNeighbours(&pieces);
  }
}

// The segment of a piece: its span, and the mean score and margin of its
// windows that had its label.
ActionSegment SegmentOf(const Track& track, const std::vector<WindowResult>& windows, const Piece& p) {
  ActionSegment s;
  s.track_local_id = track.local_id;
  s.label = p.label;
  s.start_frame = track.points[p.first_point].frame_index;
  s.end_frame = track.points[p.last_point].frame_index;
  s.start_ms = track.points[p.first_point].timestamp_ms;
  s.end_ms = track.points[p.last_point].timestamp_ms;
  double score = 0, margin = 0;
  int count = 0;
  for (int w : p.windows) {
    if (windows[w].label != p.label) continue;
    score += windows[w].score;
    margin += windows[w].margin;
    ++count;
  }
  s.score = count > 0 ? score / count : 0;
  s.margin = count > 0 ? margin / count : 0;
  return s;
}

}  // namespace

std::vector<ActionSegment> SegmentsFromWindows(const Track& track, const std::vector<WindowResult>& windows,
                                               const SegmenterOptions& options) {
  std::vector<ActionSegment> segments;
  if (windows.empty() || track.points.empty()) return segments;
  const int last_point = static_cast<int>(track.points.size()) - 1;
  std::vector<Piece> pieces = OwnedPieces(windows, SmoothLabels(windows, options.hysteresis_windows), last_point);
  AbsorbShortPieces(track, windows, options.min_segment_s, &pieces);
  // A lone piece shorter than the minimum (a short track) is kept: it is all we know.
  for (const Piece& p : pieces) segments.push_back(SegmentOf(track, windows, p));
  return segments;
}

}  // namespace vidx
