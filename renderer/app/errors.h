// How a Prism tool reports failure: ONE line "TOOL: message" on stderr and exit status 1 (runtime error) or 2
// (usage error, CLI11's parse errors included). Scripts rely on the single line and the status.
#pragma once
#include <CLI/CLI.hpp>

#include <optional>
#include <string_view>

namespace prism::app {

inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

// Prints "TOOL: message" (newlines in message become spaces, so it stays one line). Returns kExitError.
int printError(std::string_view tool, std::string_view message);
// The same with exit status `code` (kExitUsage for usage errors: the line ends with " (see --help)").
int printError(std::string_view tool, std::string_view message, int code);
// printError, then exit(1) at once: for a main that cannot return (local destructors do not run).
[[noreturn]] void exitWithError(std::string_view tool, std::string_view message);

// Parses the command line. nullopt: go on; otherwise the exit status (0 after --help, 2 after a usage error,
// reported in one line "TOOL: what (see --help)").
std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv, std::string_view tool);

// A check for positional file arguments: an empty value (`prism-render "$SCENE"` with SCENE unset) is a usage
// error, not the argument left out. parseCommandLine refuses an empty value of every named option before
// this check runs, so on those it is only a second net.
const CLI::Validator& nonEmpty();

}  // namespace prism::app
