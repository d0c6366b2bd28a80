// What every frond subcommand shares: exit codes, one-line errors, the flags that set up a
// Vulkan device, and the parsing of values CLI11 does not know (WxH sizes).
#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/gpu/context.h"
#include "engine/sim/wind.h"

namespace frond::cli {

// Exit codes: documented in `frond --help`.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;     // the work failed (device, file system)
inline constexpr int kExitUsage = 2;       // bad input: flag, scene file, model
inline constexpr int kExitValidation = 3;  // the Vulkan validation layer reported a message

// Prints "frond <command>: <message>" on stderr; returns `code`.
int fail(const std::string& command, const std::string& message, int code);

struct DeviceFlags {
    std::string device;     // --device NAME
    bool validate = false;  // --validate
};
void addDeviceFlags(CLI::App& app, DeviceFlags& flags);
gpu::ContextOptions contextOptions(const DeviceFlags& flags);

// Rejects NaN and infinities, which CLI::Range lets through.
CLI::Validator finiteNumber();

// "X,Y,Z" of finite numbers. Returns an empty string on success, else what was wrong.
std::string parseVec3(const std::string& flag, const std::string& text, float out[3]);

// The motion flags render, view, trace and bench share (paper 5.1): they override the scene.
struct WindFlags {
    std::string wind;        // --wind X,Y,Z
    bool randomWind = false; // --random-wind
    double cutAt = -1.0;     // --cut-at SECONDS
    int64_t windSeed = -1;   // --wind-seed S
};
void addWindFlags(CLI::App& app, WindFlags& flags);
// Applies the flags to the scene's wind; returns an empty string or the error.
std::string applyWindFlags(const WindFlags& flags, WindDef& wind);

// --model FILE.gltf|FILE.glb: the plant from a glTF file instead of the generated one (it
// replaces the scene's model.file; the scene's model.parts still apply).
inline void addModelFlag(CLI::App& app, std::string& file) {
    app.add_option("--model", file,
                   "Plant from a glTF 2.0 file (.gltf or .glb) instead of the generated one; "
                   "`frond info FILE` shows how it is cut into parts")
        ->option_text("FILE");
}

// "WxH" with 1 <= W, H <= maxSide. Returns an empty string on success, else what was wrong.
std::string parseSize(const std::string& text, int maxSide, int& width, int& height);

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
