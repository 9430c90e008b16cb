// XML through pugixml (Debian's libpugixml-dev) for the annotation formats:
// loading outside text with errors that name the file and line, strict
// numbers from attributes and element text, and writing a document to text.
// pugixml expands only the predefined and numeric character references (no
// DTD, no external entities), so a file cannot make it read or grow.
#pragma once

#include <cstdint>
#include <string>

#include <pugixml.hpp>

#include "core/status.h"

namespace vidx {

// Parses `text` into `doc`; Corrupt "<source>:<line>: <what pugixml found>".
Status LoadXml(const std::string& text, const std::string& source, pugi::xml_document* doc);
// LoadXml for a format whose root element is <root>; returns that element.
// Corrupt "<source>: not <file_kind> (its root element is <x>, <format>'s is
// <root>)" for another root, e.g. file_kind "an ELAN file", format "ELAN".
StatusOr<pugi::xml_node> LoadXmlRoot(const std::string& text, const std::string& source, const std::string& root,
                                     const std::string& file_kind, const std::string& format, pugi::xml_document* doc);

// The number in `text` (the whole of it, spaces around allowed), finite.
// Corrupt "<where>: '<text>' is not a number" otherwise.
StatusOr<double> ParseXmlNumber(const std::string& text, const std::string& where);
// An integer in [lo, hi].
StatusOr<int64_t> ParseXmlInteger(const std::string& text, int64_t lo, int64_t hi, const std::string& where);

// The 1-based line of `node` in `text` (the document it was loaded from).
int64_t XmlLine(const std::string& text, const pugi::xml_node& node);

// The document as UTF-8 text with an XML declaration, indented by two spaces.
std::string SaveXml(const pugi::xml_document& doc);

}  // namespace vidx
