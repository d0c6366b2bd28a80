// frond: animates small plants in wind (Wong and Datta), skinned on the GPU with Vulkan.
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.h"
#include "engine/app/allocator.h"
#include "engine/base/failure.h"

namespace {

constexpr const char* kDescription =
    "frond animates small plants in wind in real time, after Wong and Datta's \"Animating\n"
    "Real-time Realistic Movements in Small Plants\": stems and leaves are cut into\n"
    "equal-length segments, each turned by quaternions from wind and gravity, and the\n"
    "segment matrices skin the mesh in a Vulkan vertex shader.\n\n"
    "Exit codes: 0 success, 1 the work failed (device, file system, memory), 2 bad input\n"
    "(flag, scene file, model), 3 the Vulkan validation layer reported a message, 130 or\n"
    "143 stopped by SIGINT or SIGTERM (what the run wrote is removed).\n";

}  // namespace

int main(int argc, char** argv) {
    (void)frond::app::tuneAllocator();  // before any thread starts; engine/app/allocator.cpp says why
    CLI::App app{kDescription, "frond"};
    app.set_version_flag("--version", std::string("frond ") + FROND_VERSION + " (" + frond::cli::kCommit + ")");
    app.require_subcommand(1);
    app.failure_message(CLI::FailureMessage::simple);

    std::vector<frond::cli::Command> commands;
    commands.push_back(frond::cli::addRenderCommand(app));
    commands.push_back(frond::cli::addBenchCommand(app));
    commands.push_back(frond::cli::addTraceCommand(app));
    commands.push_back(frond::cli::addViewCommand(app));
    commands.push_back(frond::cli::addInfoCommand(app));
    commands.push_back(frond::cli::addExportCommand(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string where = "frond", why = e.what();
        for (const CLI::App* sub : app.get_subcommands()) {
            where += " " + sub->get_name();
            // A choice's validator meets an empty value first; say what was wrong with it.
            if (frond::Status given = frond::app::checkEmptyValues(*sub); !given) why = given.error();
        }
        std::fprintf(stderr, "%s: %s (see '%s --help')\n", where.c_str(), why.c_str(), where.c_str());
        return frond::cli::kExitUsage;
    }
    for (const frond::cli::Command& c : commands) {
        if (!c.app->parsed()) continue;
        const std::string name = c.app->get_name();
        if (frond::Status given = frond::app::checkEmptyValues(*c.app); !given)
            return frond::cli::fail(name, given.error() + " (see 'frond " + name + " --help')", frond::cli::kExitUsage);
        try {
            return c.run();
        } catch (const std::bad_alloc& e) {
            // The last resort: a field or frame the estimates let through (engine/base/memory.h),
            // a Vulkan allocation that failed, or new itself. One line, exit 1, never an abort.
            const std::string what = e.what();
            return frond::cli::fail(name, what == std::bad_alloc().what() ? "out of memory (" + what + ")" : what,
                                    frond::cli::kExitFailure);
        } catch (const frond::SystemFailure& e) {
            // A failed Vulkan call or a lost device (engine/base/failure.h): one line, exit 1.
            return frond::cli::fail(name, e.what(), frond::cli::kExitFailure);
        }
    }
    return frond::cli::kExitUsage;
}
