// Small text helpers for option values: comma-separated lists of names and of
// numbers (labels, file names, camera angles).
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace vidx {

// The items of a `separator`-separated list, each trimmed of spaces and tabs;
// empty items are dropped ("a, b,,c" -> {"a", "b", "c"}; "" -> {}).
std::vector<std::string> SplitList(const std::string& text, char separator = ',');

// The comma-separated numbers of option `field`, each in [lo, hi].
// InvalidArgument naming the field if an item is not a number, is out of
// range, or the list is empty.
// The shortest text of `x` that strtod reads back as exactly `x` (for files
// that must round-trip: MOT text, CVAT XML, KW18): "20", "0.1", "1e+20".
std::string FormatShortestDouble(double x);

StatusOr<std::vector<double>> ParseNumberList(const std::string& field, const std::string& text, double lo, double hi);

}  // namespace vidx
