// What every frond subcommand shares: exit codes, one-line errors, and the device set-up from
// the shared flags (engine/app/flags.h holds the table of flags itself).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "commit.h"
#include "engine/app/flags.h"
#include "engine/gpu/context.h"
#include "engine/gpu/renderer.h"
#include "engine/stage/stage.h"

namespace frond::cli {

// Exit codes: documented in `frond --help`.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     // the work failed (device, file system)
inline constexpr int kExitUsage = 2;       // bad input: flag, scene file, model
inline constexpr int kExitValidation = 3;  // the Vulkan validation layer reported a message

// Prints "frond <command>: <message>" on stderr; returns `code`.
int fail(const std::string& command, const std::string& message, int code);

// Why `flag`'s file `path` may not be written (engine/base/file.h's checkOutputPath: a link, a
// device, a directory): "FLAG PATH: is ..."; fine when it may, or `path` is empty.
Status checkOutputFlag(const char* flag, const std::string& path);

// A FieldCheck (engine/stage/stage.h) that refuses a field the device cannot draw before the
// field is built (gpu::requireFieldOnDevice): for a field large enough to meet a device's
// limits it makes the command's context early, into `early`; a smaller field makes none.
FieldCheck deviceFieldCheck(const app::SceneFlags& flags, std::optional<gpu::Context>& early);
// The same against a context the command has made already.
FieldCheck deviceFieldCheck(const gpu::Context& ctx);

// The context options of --device and --validate.
gpu::ContextOptions contextOptions(const app::SceneFlags& flags);

// --skinning's path.
gpu::Skinning skinningOf(const app::SceneFlags& flags);

// The model loader's warnings (ignored primitives, unreadable textures), one stderr line each.
void printModelWarnings(const std::string& command, const std::string& file, const Stage& stage);

// The renderer's material warnings (a texture that draws white, and why), one stderr line each.
void printMaterialWarnings(const std::string& command, const std::vector<std::string>& warnings);

// Exit code for the end of a command that used Vulkan: kExitValidation if the layer spoke.
int finishWithValidation(const std::string& command, const gpu::Context& ctx, int code);

// A subcommand: its CLI11 app, and what runs once its flags parsed; returns the exit code.
struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

Command addRenderCommand(CLI::App& root);
Command addBenchCommand(CLI::App& root);
Command addTraceCommand(CLI::App& root);
Command addViewCommand(CLI::App& root);
Command addInfoCommand(CLI::App& root);
Command addExportCommand(CLI::App& root);

}  // namespace frond::cli
