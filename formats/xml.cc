#include "formats/xml.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/limits.h"

namespace vidx {
namespace {

int64_t LineAt(const std::string& text, ptrdiff_t offset) {
  if (offset < 0) return 1;
  const auto end = text.begin() + std::min<ptrdiff_t>(offset, static_cast<ptrdiff_t>(text.size()));
  return 1 + std::count(text.begin(), end, '\n');
}

std::string Trimmed(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

}  // namespace

Status LoadXml(const std::string& text, const std::string& source, pugi::xml_document* doc) {
  const pugi::xml_parse_result result = doc->load_buffer(text.data(), text.size(), pugi::parse_default);
  if (!result) {
    return Status::Corrupt(source + ":" + std::to_string(LineAt(text, result.offset)) + ": not well-formed XML (" +
                           result.description() + ")");
  }
  return Status::Ok();
}

StatusOr<pugi::xml_node> LoadXmlRoot(const std::string& text, const std::string& source, const std::string& root,
                                     const std::string& file_kind, const std::string& format, pugi::xml_document* doc) {
  VIDX_RETURN_IF_ERROR(LoadXml(text, source, doc));
  pugi::xml_node element = doc->document_element();
  if (element.name() != root) {
    return Status::Corrupt(source + ": not " + file_kind + " (its root element is <" + Printable(element.name()) +
                           ">, " + format + "'s is <" + root + ">)");
  }
  return element;
}

StatusOr<double> ParseXmlNumber(const std::string& text, const std::string& where) {
  const std::string t = Trimmed(text);
  char* end = nullptr;
  errno = 0;
  const double v = t.empty() ? 0 : std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v)) {
    return Status::Corrupt(where + ": '" + Printable(text) + "' is not a finite number");
  }
  return v;
}

StatusOr<int64_t> ParseXmlInteger(const std::string& text, int64_t lo, int64_t hi, const std::string& where) {
  const std::string t = Trimmed(text);
  char* end = nullptr;
  errno = 0;
  const long long v = t.empty() ? 0 : std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE) {
    return Status::Corrupt(where + ": '" + Printable(text) + "' is not an integer");
  }
  if (v < lo || v > hi) {
    return Status::Corrupt(where + ": " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
  }
  return static_cast<int64_t>(v);
}

int64_t XmlLine(const std::string& text, const pugi::xml_node& node) { return LineAt(text, node.offset_debug()); }

std::string SaveXml(const pugi::xml_document& doc) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  doc.save(out, "  ", pugi::format_default | pugi::format_no_declaration, pugi::encoding_utf8);
  return out.str();
}

}  // namespace vidx
