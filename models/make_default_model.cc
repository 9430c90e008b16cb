// vidx_make_default_model: renders the procedural training set, trains the
// default action model and writes it with its provenance (models/README.md).
//   vidx_make_default_model --out build/models/default.vidxmodel
// writes default.vidxmodel and default.provenance.json (next to it unless
// --provenance says otherwise), each atomically. Every field of
// DefaultModelOptions is an option (--performers, --clips.fps, --recognizer.*).
// Exit codes: 0 ok, 1 failure, 2 usage error.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "core/options.h"
#include "models/default_model.h"

int main(int argc, char** argv) {
  CLI::App app{"Make vidx's default action model from procedural walk/run renderings"};
  std::string out_path = "default.vidxmodel", provenance_path;
  vidx::DefaultModelOptions options;
  app.add_option("--out", out_path, "model file to write");
  app.add_option("--provenance", provenance_path,
                 "provenance JSON to write (default: default.provenance.json beside --out)");
  vidx::ForEachOption(
      options, [&](const std::string& name, auto& field, const char* doc) { app.add_option("--" + name, field, doc); });
  CLI11_PARSE(app, argc, argv);
  if (vidx::Status s = options.Validate(); !s.ok()) {
    std::fprintf(stderr, "vidx_make_default_model: %s\n", s.ToString().c_str());
    return 2;
  }
  if (provenance_path.empty()) {
    provenance_path = (std::filesystem::path(out_path).parent_path() / "default.provenance.json").string();
  }
  const auto start = std::chrono::steady_clock::now();
  vidx::StatusOr<vidx::ActionModel> model = vidx::MakeDefaultModel(options);
  if (!model.ok()) {
    std::fprintf(stderr, "vidx_make_default_model: %s\n", model.status().ToString().c_str());
    return 1;
  }
  const std::string bytes = vidx::SerializeActionModel(*model);
  for (const auto& [path, content] :
       {std::make_pair(out_path, bytes),
        std::make_pair(provenance_path, vidx::DefaultModelProvenanceJson(options, *model))}) {
    if (vidx::Status s = vidx::WriteFileAtomically(path, content); !s.ok()) {
      std::fprintf(stderr, "vidx_make_default_model: %s\n", s.ToString().c_str());
      return 1;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string labels;
  for (const std::string& l : model->labels) labels += (labels.empty() ? "" : ",") + l;
  std::printf("default model: labels %s, %zu reference clips, %d eigenvectors, %.1f kB -> %s (%.1f s)\n",
              labels.c_str(), model->references.size(), model->num_eigenvectors(), bytes.size() / 1024.0,
              out_path.c_str(), seconds);
  return 0;
}
