// `--config FILE` for every command: a site's settings in one TOML (or INI)
// file, read by CLI11 and equal to the flags. Sections name commands
// ([index], [export.tracks]); keys are option names without the dashes (db,
// min-duration, tracker.background.training_period_s, or the same nested as
// [index.tracker.background] training_period_s = 3). Keys before any section
// apply to every command that has that option (db = "site.db"). Flags on the
// command line win over the file.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vidx {

// Adds --config FILE to `app` (a regular readable file of at most
// kMaxTextFileBytes) and the reader that routes its keys to the commands.
// Call before the commands are added, so that they inherit it, and let
// options fall through to `app` so that --config may follow the command.
void AddConfigFileOption(CLI::App* app);

// The keys of `text` (a config file) routed to the commands of `root`:
// each item's parents are the command path, its name the option's long name.
// Throws CLI::ConfigError naming the key for a section that is no command,
// a key no command (or not that command) has, or a section-less key that
// no command has.
std::vector<CLI::ConfigItem> RouteConfigText(const CLI::App& root, std::istream& text);

// The options in effect of command `command` (defaults, then the config
// file, then the flags) as a config file with a section for the command,
// each option with its description: what `vidx index --print-config` prints.
std::string EffectiveConfig(const CLI::App& command);

}  // namespace vidx
