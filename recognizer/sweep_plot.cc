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

}  // namespace

cv::Mat PlotSweep(const std::vector<SweepRow>& rows, const SweepPlotOptions& options) {
  cv::Mat image(options.height_px, options.width_px, CV_8UC3, cv::Scalar::all(255));
  const std::string parameter = rows.empty() ? "" : rows.front().parameter;
  const std::string title = options.title.empty() ? parameter + " sweep" : options.title;
  const int left = 60, right = 20, top = 40, bottom = 50;
  const cv::Rect area(left, top, options.width_px - left - right,
                      options.height_px - top - bottom);
  const cv::Scalar black(0, 0, 0), grid(220, 220, 220);
  cv::putText(image, title, cv::Point(left, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, black, 1,
              cv::LINE_AA);

  // Distinct values in first-seen order, and their x positions.
  std::vector<std::string> values;
  for (const SweepRow& row : rows) {
    if (std::find(values.begin(), values.end(), row.value) == values.end()) {
      values.push_back(row.value);
    }
  }
  bool numeric = !values.empty();
  std::vector<double> xs;
  for (const std::string& value : values) {
    double x = 0;
    numeric = numeric && AsNumber(value, &x);
    xs.push_back(x);
  }
  if (!numeric) {
    for (size_t i = 0; i < xs.size(); ++i) xs[i] = static_cast<double>(i);
  }
  const double x_min = xs.empty() ? 0 : *std::min_element(xs.begin(), xs.end());
  double x_max = xs.empty() ? 1 : *std::max_element(xs.begin(), xs.end());
  if (x_max <= x_min) x_max = x_min + 1;
  auto px = [&](double x) {
    return area.x + static_cast<int>((x - x_min) / (x_max - x_min) * area.width);
  };
  auto py = [&](double accuracy) {
    return area.y + area.height - static_cast<int>(accuracy * area.height);
  };

  // Axes, grid and labels.
  char text[64];
  for (int percent = 0; percent <= 100; percent += 20) {
    const int y = py(percent / 100.0);
    cv::line(image, cv::Point(area.x, y), cv::Point(area.x + area.width, y), grid, 1);
    std::snprintf(text, sizeof(text), "%d%%", percent);
    cv::putText(image, text, cv::Point(8, y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1,
                cv::LINE_AA);
  }
  cv::rectangle(image, area, black, 1);
  const size_t label_step = std::max<size_t>(1, values.size() / 12);
  for (size_t i = 0; i < values.size(); i += label_step) {
    const int x = px(xs[i]);
    cv::line(image, cv::Point(x, area.y + area.height), cv::Point(x, area.y + area.height + 4),
             black, 1);
    cv::putText(image, values[i], cv::Point(x - 10, area.y + area.height + 20),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::putText(image, parameter, cv::Point(area.x + area.width / 2, options.height_px - 10),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);

  // One line per classifier.
  const std::map<std::string, cv::Scalar> colours = {
      {"md", cv::Scalar(200, 120, 0)}, {"mad", cv::Scalar(0, 150, 0)}, {"mda", cv::Scalar(0, 0, 220)}};
  std::map<std::string, std::vector<cv::Point>> lines;
  for (const SweepRow& row : rows) {
    const size_t i = static_cast<size_t>(
        std::find(values.begin(), values.end(), row.value) - values.begin());
    lines[row.classifier].push_back(cv::Point(px(xs[i]), py(row.accuracy)));
  }
  int legend_y = area.y + 15;
  for (const auto& [classifier, points] : lines) {
    auto found = colours.find(classifier);
    const cv::Scalar colour = found != colours.end() ? found->second : black;
    cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
    for (const cv::Point& p : points) cv::circle(image, p, 3, colour, cv::FILLED, cv::LINE_AA);
    cv::line(image, cv::Point(area.x + area.width - 70, legend_y - 4),
             cv::Point(area.x + area.width - 50, legend_y - 4), colour, 2);
    cv::putText(image, classifier, cv::Point(area.x + area.width - 45, legend_y),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
    legend_y += 18;
  }
  return image;
}

}  // namespace vidx
