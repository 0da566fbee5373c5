#include "app/errors.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/log.h"

namespace prism::app {

int printError(std::string_view tool, std::string_view message, int code) {
    std::string line = log::printable(message);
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

namespace {

// The options of `app` (and of its nameless option groups) that take a value: CLI11 would read an empty value as
// 0 or "" for some types, and take a following option name as the value ("-o --size"), so both are usage
// errors here, whatever the option's type. A named subcommand on the line (prism-image convert) owns what follows.
std::optional<std::string> misusedValue(CLI::App& app, int argc, char** argv) {
    CLI::App* current = &app;
    // The option's name as --help shows it ("--output" for -o), or empty when `name` takes no value.
    auto takesValue = [&](const std::string& name) -> std::string {
        const CLI::Option* opt = current->get_option_no_throw(name);
        if (!opt || opt->get_positional() || opt->get_items_expected_max() <= 0 || opt->get_type_size_min() <= 0)
            return {};
        return opt->get_name();
    };
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--") break;
        if (arg.size() < 2 || arg[0] != '-') {
            const auto subs = current->get_subcommands([&](CLI::App* s) { return s->check_name(arg); });
            if (!subs.empty()) current = subs.front();
            continue;
        }
        if (const size_t eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
            if (const std::string name = takesValue(arg.substr(0, eq)); eq + 1 == arg.size() && !name.empty())
                return name + ": empty value";
            continue;
        }
        const std::string name = takesValue(arg);
        if (name.empty() || i + 1 >= argc) continue;
        const std::string value = argv[++i];
        if (value.empty()) return name + ": empty value";
        if (value.size() > 1 && value[0] == '-' && current->get_option_no_throw(value.substr(0, value.find('='))))
            return name + ": missing value (the next argument is the option " + value + ")";
    }
    return std::nullopt;
}

}  // namespace

std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv, std::string_view tool) {
    // --help wins over everything else on the line, as CLI11 has it.
    bool help = false;
    for (int i = 1; i < argc; ++i) help = help || std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h";
    if (!help)
        if (auto bad = misusedValue(app, argc, argv)) return printError(tool, *bad, kExitUsage);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11's wording for an option given twice, in this project's.
        std::string what = e.what();
        const std::string twice = "At Most 1 required but received ";
        if (const size_t at = what.find(twice); at != std::string::npos)
            what = what.substr(0, at) + "given " + what.substr(at + twice.size()) + " times (once at most)";
        return printError(tool, what, kExitUsage);
    }
    return std::nullopt;
}

}  // namespace prism::app
