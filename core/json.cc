#include "core/json.h"

#include <stdexcept>

namespace vidx {
namespace {

struct TooDeep : std::runtime_error {
  TooDeep() : std::runtime_error("too deep") {}
};

}  // namespace

StatusOr<nlohmann::json> ParseJsonText(const std::string& text, const std::string& source) {
  // The callback sees each value's depth while parsing, before the nested
  // value is built; throwing stops the parser at once.
  const nlohmann::json::parser_callback_t bound = [](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxJsonDepth) throw TooDeep();
    return true;
  };
  try {
    return nlohmann::json::parse(text, bound);
  } catch (const TooDeep&) {
    return Status::Corrupt(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  } catch (const nlohmann::json::parse_error& e) {
    return Status::Corrupt(source + ": not valid JSON (at byte " + std::to_string(e.byte) + ": " +
                           Printable(e.what(), 160) + ")");
  } catch (const nlohmann::json::exception& e) {
    // Not a syntax error but still bad input, e.g. a number beyond double (1e999).
    return Status::Corrupt(source + ": not valid JSON (" + Printable(e.what(), 160) + ")");
  }
}

}  // namespace vidx
