#include "recognizer/sweep_plot.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace vidx {
namespace {

bool AsNumber(const std::string& text, double* value) {
  std::istringstream s(text);
  s >> *value;
  return !s.fail() && s.eof();
}

// The x axis: the distinct values in first-seen order at their numeric
// positions (or at 0, 1, 2, ... when a value is not a number), and the plot
// area they map into.
struct SweepAxes {
  std::vector<std::string> values;
  std::vector<double> xs;
  double x_min = 0;
  double x_max = 1;
  cv::Rect area;

  int Px(double x) const { return area.x + static_cast<int>((x - x_min) / (x_max - x_min) * area.width); }
  int Py(double accuracy) const { return area.y + area.height - static_cast<int>(accuracy * area.height); }
  size_t IndexOf(const std::string& value) const {
    return static_cast<size_t>(std::find(values.begin(), values.end(), value) - values.begin());
  }
};

SweepAxes MakeAxes(const std::vector<SweepRow>& rows, const cv::Rect& area) {
  SweepAxes axes;
  axes.area = area;
  for (const SweepRow& row : rows) {
    if (std::find(axes.values.begin(), axes.values.end(), row.value) == axes.values.end()) {
      axes.values.push_back(row.value);
    }
  }
  bool numeric = !axes.values.empty();
  for (const std::string& value : axes.values) {
    double x = 0;
    numeric = numeric && AsNumber(value, &x);
    axes.xs.push_back(x);
  }
  if (!numeric) {
    for (size_t i = 0; i < axes.xs.size(); ++i) axes.xs[i] = static_cast<double>(i);
  }
  axes.x_min = axes.xs.empty() ? 0 : *std::min_element(axes.xs.begin(), axes.xs.end());
  axes.x_max = axes.xs.empty() ? 1 : *std::max_element(axes.xs.begin(), axes.xs.end());
  if (axes.x_max <= axes.x_min) axes.x_max = axes.x_min + 1;
  return axes;
}

// Axes, grid and labels: accuracy every 20% on y, at most about 12 values on x.
void DrawAxes(const SweepAxes& axes, const std::string& parameter, const SweepPlotOptions& options, cv::Mat& image) {
  const cv::Scalar black(0, 0, 0), grid(220, 220, 220);
  const cv::Rect& area = axes.area;
  char text[64];
  for (int percent = 0; percent <= 100; percent += 20) {
    const int y = axes.Py(percent / 100.0);
    cv::line(image, cv::Point(area.x, y), cv::Point(area.x + area.width, y), grid, 1);
    std::snprintf(text, sizeof(text), "%d%%", percent);
    cv::putText(image, text, cv::Point(8, y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
  }
  cv::rectangle(image, area, black, 1);
  const size_t label_step = std::max<size_t>(1, axes.values.size() / 12);
  for (size_t i = 0; i < axes.values.size(); i += label_step) {
    const int x = axes.Px(axes.xs[i]);
    cv::line(image, cv::Point(x, area.y + area.height), cv::Point(x, area.y + area.height + 4), black, 1);
    cv::putText(image, axes.values[i], cv::Point(x - 10, area.y + area.height + 20), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                black, 1, cv::LINE_AA);
  }
  cv::putText(image, parameter, cv::Point(area.x + area.width / 2, options.height_px - 10), cv::FONT_HERSHEY_SIMPLEX,
              0.5, black, 1, cv::LINE_AA);
}

// One line per classifier, with its legend entry.
void DrawClassifierLines(const SweepAxes& axes, const std::vector<SweepRow>& rows, cv::Mat& image) {
  const cv::Scalar black(0, 0, 0);
  const cv::Rect& area = axes.area;
  const std::map<std::string, cv::Scalar> colours = {
      {"md", cv::Scalar(200, 120, 0)}, {"mad", cv::Scalar(0, 150, 0)}, {"mda", cv::Scalar(0, 0, 220)}};
  std::map<std::string, std::vector<cv::Point>> lines;
  for (const SweepRow& row : rows) {
    const size_t i = axes.IndexOf(row.value);
    lines[row.classifier].push_back(cv::Point(axes.Px(axes.xs[i]), axes.Py(row.accuracy)));
  }
  int legend_y = area.y + 15;
  for (const auto& [classifier, points] : lines) {
    auto found = colours.find(classifier);
    const cv::Scalar colour = found != colours.end() ? found->second : black;
    cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
    for (const cv::Point& p : points) cv::circle(image, p, 3, colour, cv::FILLED, cv::LINE_AA);
    cv::line(image, cv::Point(area.x + area.width - 70, legend_y - 4),
             cv::Point(area.x + area.width - 50, legend_y - 4), colour, 2);
    cv::putText(image, classifier, cv::Point(area.x + area.width - 45, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                colour, 1, cv::LINE_AA);
    legend_y += 18;
  }
}

}  // namespace

cv::Mat PlotSweep(const std::vector<SweepRow>& rows, const SweepPlotOptions& options) {
  cv::Mat image(options.height_px, options.width_px, CV_8UC3, cv::Scalar::all(255));
  const std::string parameter = rows.empty() ? "" : rows.front().parameter;
  const std::string title = options.title.empty() ? parameter + " sweep" : options.title;
  const int left = 60, right = 20, top = 40, bottom = 50;
  const cv::Rect area(left, top, options.width_px - left - right, options.height_px - top - bottom);
  cv::putText(image, title, cv::Point(left, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const SweepAxes axes = MakeAxes(rows, area);
  DrawAxes(axes, parameter, options, image);
  DrawClassifierLines(axes, rows, image);
  return image;
}

}  // namespace vidx
