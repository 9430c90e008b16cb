#include "cli/config_file.h"

#include <filesystem>
#include <sstream>

#include "core/files.h"
#include "core/limits.h"

namespace vidx {
namespace {

// The command at `path` below `root`, or nullptr.
const CLI::App* CommandAt(const CLI::App& root, const std::vector<std::string>& path, size_t n) {
  const CLI::App* app = &root;
  for (size_t i = 0; i < n; ++i) {
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; })) {
      if (sub->get_name() == path[i]) next = sub;
    }
    if (next == nullptr) return nullptr;
    app = next;
  }
  return app;
}

// An option by its long name, or a positional by its name (as CLI11 looks
// config keys up).
bool HasOption(const CLI::App& app, const std::string& name) {
  const CLI::Option* option = app.get_option_no_throw("--" + name);
  if (option == nullptr) option = app.get_option_no_throw(name);
  return option != nullptr && option->get_configurable();
}

std::vector<std::string> CommandPath(const CLI::App& app) {
  std::vector<std::string> path;
  for (const CLI::App* a = &app; a->get_parent() != nullptr; a = a->get_parent())
    path.insert(path.begin(), a->get_name());
  return path;
}

// Every command below `app` (recursively) with option `name`.
void CommandsWith(const CLI::App& app, const std::string& name, std::vector<const CLI::App*>* out) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (HasOption(*sub, name)) out->push_back(sub);
    CommandsWith(*sub, name, out);
  }
}

std::string Joined(const std::vector<std::string>& parts, size_t from) {
  std::string out;
  for (size_t i = from; i < parts.size(); ++i) out += (out.empty() ? "" : ".") + parts[i];
  return out;
}

// The commands and option name of one key.
void Route(const CLI::App& root, const CLI::ConfigItem& item, std::vector<CLI::ConfigItem>* out) {
  size_t depth = 0;  // Leading parents that name commands.
  while (depth < item.parents.size() && CommandAt(root, item.parents, depth + 1) != nullptr) ++depth;
  const CLI::App* command = CommandAt(root, item.parents, depth);
  if (item.name == "++" || item.name == "--") {  // A section opens or closes.
    if (depth == 0 && !item.parents.empty() && item.parents[0] != "default") {
      throw CLI::ConfigError("config file: [" + Joined(item.parents, 0) + "] is not a vidx command");
    }
    return;  // Sections are read for their keys; they run no command.
  }
  std::vector<std::string> parts = item.parents;
  parts.push_back(item.name);
  const std::string name = Joined(parts, depth);
  if (depth > 0) {
    if (!HasOption(*command, name)) {
      throw CLI::ConfigError("config file: `vidx " + Joined(CommandPath(*command), 0) + "` has no option --" + name +
                             " (see `vidx " + Joined(CommandPath(*command), 0) + " --help`)");
    }
    out->push_back({CommandPath(*command), name, item.inputs});
    return;
  }
  std::vector<const CLI::App*> with;
  CommandsWith(root, name, &with);
  if (with.empty()) throw CLI::ConfigError("config file: no vidx command has an option --" + name);
  for (const CLI::App* app : with) out->push_back({CommandPath(*app), name, item.inputs});
}

class CommandConfig : public CLI::ConfigTOML {
 public:
  explicit CommandConfig(const CLI::App* root) : root_(root) {}
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    try {
      return RouteConfigText(*root_, input);
    } catch (const CLI::ConfigError& e) {
      // Name the file: "config file vidx.toml: [x] is not a vidx command".
      const std::string prefix = "config file";
      std::string message = e.what();
      const CLI::Option* config = root_->get_config_ptr();
      if (config != nullptr && config->count() > 0 && message.rfind(prefix, 0) == 0) {
        message = prefix + " " + config->as<std::string>() + message.substr(prefix.size());
      }
      throw CLI::ConfigError(message);
    }
  }

 private:
  const CLI::App* root_;
};

const CLI::Validator& ConfigFile() {
  static const CLI::Validator validator(
      [](std::string& path) -> std::string {
        Status s = CheckReadableFile(path, "config file");
        if (!s.ok()) return s.message();
        std::error_code ec;
        if (std::filesystem::file_size(path, ec) > static_cast<uintmax_t>(kMaxTextFileBytes)) {
          return "config file " + path + " is larger than " + std::to_string(kMaxTextFileBytes >> 20) + " MB";
        }
        return "";
      },
      "FILE");
  return validator;
}

}  // namespace

std::vector<CLI::ConfigItem> RouteConfigText(const CLI::App& root, std::istream& text) {
  std::vector<CLI::ConfigItem> routed;
  for (const CLI::ConfigItem& item : CLI::ConfigTOML().from_config(text)) Route(root, item, &routed);
  return routed;
}

void AddConfigFileOption(CLI::App* app) {
  app->set_config("--config", "",
                  "read options from this TOML or INI file: [command] sections, keys as the options without "
                  "dashes; keys before any section go to every command that has them; flags win")
      ->check(ConfigFile());
  app->config_formatter(std::make_shared<CommandConfig>(app));
  app->fallthrough();
}

std::string EffectiveConfig(const CLI::App& command) {
  std::ostringstream out;
  out << "# The options of `vidx " << Joined(CommandPath(command), 0) << "` in effect; use with --config FILE.\n["
      << Joined(CommandPath(command), 0) << "]\n";
  // Options without a value or default (an empty list of paths, no camera)
  // print as key="", which would read back as one empty value: left out.
  std::istringstream blocks(
      CLI::ConfigTOML().to_config(&command, /*default_also=*/true, /*write_description=*/true, ""));
  std::string line, block, key;
  auto flush = [&]() {
    const std::string empty = "=\"\"";
    if (key.size() < empty.size() || key.compare(key.size() - empty.size(), empty.size(), empty) != 0) out << block;
    block.clear();
    key.clear();
  };
  while (std::getline(blocks, line)) {
    block += line + "\n";
    if (!line.empty() && line[0] != '#' && line[0] != '[') key = line;
    if (line.empty()) flush();
  }
  flush();
  return out.str();
}

}  // namespace vidx
