#include "core/json.h"

#include <functional>
#include <stdexcept>
#include <vector>

namespace vidx {
namespace {

struct TooDeep : std::runtime_error {
  TooDeep() : std::runtime_error("too deep") {}
};

struct TooMany : std::runtime_error {
  TooMany() : std::runtime_error("too many items") {}
};

// The parser callback's view of the document: an event at depth d is an item
// of the container at depth d - 1, and a container opening at depth d starts
// its own count.
class ItemCounter {
 public:
  explicit ItemCounter(const JsonLimits& limits) : limits_(limits) {}

  bool operator()(int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    using Event = nlohmann::json::parse_event_t;
    if (depth > limits_.max_depth) throw TooDeep();
    const bool opens = event == Event::array_start || event == Event::object_start;
    if ((opens || event == Event::value) && depth > 0 && ++items_[depth - 1] > limits_.max_items) throw TooMany();
    if (opens) {
      if (items_.size() <= static_cast<size_t>(depth)) items_.resize(depth + 1);
      items_[depth] = 0;
    }
    return true;
  }

 private:
  JsonLimits limits_;
  std::vector<size_t> items_ = std::vector<size_t>(1, 0);
};

}  // namespace

StatusOr<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source, const JsonLimits& limits) {
  // Throwing from the callback stops the parser at once, before the rest of
  // the document is read or built.
  ItemCounter counter(limits);
  try {
    return nlohmann::json::parse(text, std::ref(counter));
  } catch (const TooDeep&) {
    return Status::Corrupt(source + ": JSON nested deeper than " + std::to_string(limits.max_depth) + " levels");
  } catch (const TooMany&) {
    return Status::Corrupt(source + ": a JSON array or object holds more than " + std::to_string(limits.max_items) +
                           " items");
  } catch (const nlohmann::json::parse_error& e) {
    return Status::Corrupt(source + ": not valid JSON (at byte " + std::to_string(e.byte) + ": " +
                           Printable(e.what(), 160) + ")");
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error but still bad input, e.g. a number beyond double (1e999).
    return Status::Corrupt(source + ": not valid JSON (" + Printable(e.what(), 160) + ")");
  }
}

}  // namespace vidx
