// Fuzz target bodies for the annotation formats (formats/) and the config
// file (cli/config_file.h); declared in fuzz/targets.h.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli.h"
#include "formats/cvat_xml.h"
#include "formats/elan.h"
#include "formats/geojson.h"
#include "formats/kw18.h"
#include "fuzz/targets.h"
#include "testing/temp_dir.h"

namespace vidx {
namespace fs = std::filesystem;
namespace {

std::string Text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// What a reader accepted, written and read again, must read (the writers and
// readers agree on every valid annotation).
template <typename Format, typename Parse>
void RoundTrip(const StatusOr<VideoAnnotation>& read, Format format, Parse parse) {
  if (!read.ok()) return;
  StatusOr<std::string> text = format(*read);
  if (!text.ok() || !parse(*text).ok()) std::abort();
}

// A config file rewritten for every input, in a folder made once per process.
struct TempConfig {
  testing::TempDir dir{"fuzz_config"};
  fs::path file = dir.File("vidx.toml");
};

}  // namespace

void FuzzCvatXml(const uint8_t* data, size_t size) {
  RoundTrip(ParseCvatXml(Text(data, size), "fuzz.xml"), FormatCvatXml,
            [](const std::string& t) { return ParseCvatXml(t, "again.xml"); });
}

void FuzzKw18(const uint8_t* data, size_t size) {
  RoundTrip(ParseKw18(Text(data, size), "fuzz.kw18"), FormatKw18,
            [](const std::string& t) { return ParseKw18(t, "again.kw18"); });
}

void FuzzGeoJson(const uint8_t* data, size_t size) {
  RoundTrip(ParseGeoJsonTrajectories(Text(data, size), "fuzz.geojson"), FormatGeoJsonTrajectories,
            [](const std::string& t) { return ParseGeoJsonTrajectories(t, "again.geojson"); });
}

void FuzzElan(const uint8_t* data, size_t size) {
  RoundTrip(
      ParseElan(Text(data, size), 25, "fuzz.eaf"), [](const VideoAnnotation& a) { return FormatElan(a, 25); },
      [](const std::string& t) { return ParseElan(t, 25, "again.eaf"); });
}

void FuzzConfig(const uint8_t* data, size_t size) {
  static TempConfig config;
  {
    std::ofstream out(config.file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  std::ostringstream out, err;
  CliContext ctx{out, err, false};
  RunCli({"index", "--config", config.file.string(), "--print-config"}, ctx);
}

}  // namespace vidx
