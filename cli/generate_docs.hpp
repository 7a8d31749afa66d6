// Man pages and bash completion generated from the CLI's own option tables (`weave --generate-man`, `--generate-completion`).
#pragma once

#include <map>
#include <string>

#include <CLI/CLI.hpp>

namespace weave::cli {

/// One roff page per command: "weave.1" for the top level (its subcommands listed), then
/// "weave-<sub>.1" for each subcommand with every visible option of its table. `version`
/// goes in the footer. Options in the hidden group ("") are left out, as in --help.
std::map<std::string, std::string> man_pages(const CLI::App& app, const std::string& version);

/// A bash script defining `_weave` and `complete -F _weave weave`: the subcommands, each one's
/// options, and file (or folder, for type DIR) names after an option that takes a value.
std::string bash_completion(const CLI::App& app);

}  // namespace weave::cli
