#include "app/errors.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace prism::app {

int printError(std::string_view tool, std::string_view message, int code) {
    std::string line(message);
    for (char& c : line)
        if (c == '\n' || c == '\r') c = ' ';
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (code == kExitUsage) line += " (see --help)";
    std::fprintf(stderr, "%.*s: %s\n", int(tool.size()), tool.data(), line.c_str());
    return code;
}

int printError(std::string_view tool, std::string_view message) { return printError(tool, message, kExitError); }

void exitWithError(std::string_view tool, std::string_view message) {
    printError(tool, message);
    std::fflush(stderr);
    std::exit(kExitError);
}

const CLI::Validator& nonEmpty() {
    static const CLI::Validator check([](std::string& v) { return v.empty() ? std::string("empty value") : std::string(); },
                                      "", "NON_EMPTY");
    return check;
}

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv, std::string_view tool) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return printError(tool, e.what(), kExitUsage);
    }
    return std::nullopt;
}

}  // namespace prism::app
