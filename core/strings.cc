#include "core/strings.h"

#include <charconv>
#include <sstream>

namespace vidx {

std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, separator)) {
    const size_t begin = item.find_first_not_of(" \t");
    if (begin == std::string::npos) continue;
    items.push_back(item.substr(begin, item.find_last_not_of(" \t") - begin + 1));
  }
  return items;
}

std::string FormatShortestDouble(double x) {
  // to_chars without a format is the shortest text that reads back exactly,
  // fixed or scientific whichever is shorter (20 -> "20", 1e-07 -> "1e-07").
  char buffer[64];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, r.ptr);
}

StatusOr<std::vector<double>> ParseNumberList(const std::string& field, const std::string& text, double lo, double hi) {
  std::vector<double> values;
  for (const std::string& item : SplitList(text)) {
    size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) return Status::InvalidArgument(field + ": '" + item + "' is not a number");
    if (!(value >= lo && value <= hi)) {
      std::ostringstream message;
      message << field << ": " << item << " is outside [" << lo << ", " << hi << "]";
      return Status::InvalidArgument(message.str());
    }
    values.push_back(value);
  }
  if (values.empty()) return Status::InvalidArgument(field + " must list at least one value");
  return values;
}

}  // namespace vidx
