// The command line's one table of flags. Every command registers the groups of flags it takes
// from here, so a flag has one name, one help text and one meaning wherever it appears, and
// one function (sceneFromFlags) turns them into the Scene every command then runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/scene/scene.h"

// CLI11's classes, declared only: its header costs each file that includes it about 10 s at -O3
// (10.8 s measured for the header alone, with the other core busy; it defines its validators in
// every file), so only the files that build options include it.
namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace frond::app {

// Which groups of flags a command takes (a bitmask of Flag values).
enum Flag : unsigned {
    kSceneFlag = 1u << 0,     // --scene FILE
    kModelFlag = 1u << 1,     // --model FILE
    kFramesFlag = 1u << 2,    // --frames N
    kFpsFlag = 1u << 3,       // --fps F
    kSizeFlag = 1u << 4,      // --size WxH
    kSegmentsFlag = 1u << 5,  // --segments N
    kPlantsFlag = 1u << 6,    // --plants N
    kSeedFlag = 1u << 7,      // --seed S (the generated plant)
    kPoseFlag = 1u << 8,      // --pose sim|rest|bend|sway
    kSkinningFlag = 1u << 9,  // --skinning gpu|cpu|static
    kWindFlags = 1u << 10,    // --wind, --random-wind, --cut-at, --wind-seed
    kDeviceFlags = 1u << 11,  // --device, --validate
    kSamplesFlag = 1u << 12,  // --samples 1|2|4|8
    kSimFlag = 1u << 13,      // --sim cpu|gpu|scalar, --simd TARGET
    kDrawFlags = 1u << 14,    // --lod auto|off|0..3, --lod-pixels PX, --cull on|off, --shadows on|off, --wind-arrows
    kForceFlags = 1u << 15,   // --push, --sphere (repeatable), --rain RATE
};

// What the flags hold once parsed. Zero, negative or empty: not given (the scene decides).
struct SceneFlags {
    std::string scene, model, size, pose, wind, sim, simd, lod, cull, shadows, impostors;
    float lodPixels = 0.0f, impostorPixels = 0.0f;
    std::string skinning = "gpu";
    int frames = 0, segments = 0, plants = 0, samples = 0;
    float fps = 0.0f;
    int64_t seed = -1, windSeed = -1;
    double cutAt = -1.0;
    bool randomWind = false;
    bool windArrows = false;
    std::string device;
    bool validate = false;
    std::vector<std::string> pushes, spheres;  // as given, one entry per --push / --sphere
    float rain = -1.0f;                        // negative: not given
};

// Registers the flags of `groups` on `app`. `skinningChoices` limits --skinning (the viewer
// has no static path).
void addSceneFlags(CLI::App& app, SceneFlags& flags, unsigned groups,
                   const std::vector<std::string>& skinningChoices = {"gpu", "cpu", "static"});

// The default scene, or --scene's file, with every given flag applied over it. Without a
// scene file and without any wind flag the plant stands in the default breeze (defaultBreeze),
// so that every command that animates shows motion. An unreadable scene or model, or a bad
// flag value, is an Error naming the file or flag and the value.
Result<Scene> sceneFromFlags(const SceneFlags& flags);

// A light randomised wind: what a plant moves in when nothing says otherwise.
WindDef defaultBreeze(const WindDef& base);

// True when any of the wind flags was given.
bool windFlagsGiven(const SceneFlags& flags);

// --push, --sphere and --rain (engine/app/force_flags.cpp), and their values added to `forces`
// (pushes and spheres after the scene's own; --rain replaces the rate), or one line naming the
// flag and the value.
void addForceFlags(CLI::App& app, SceneFlags& flags);
Status applyForceFlags(const SceneFlags& flags, ForcesDef& forces);

// The first option of `app` (a parsed command) given an empty value ("--size ''"), as one
// line naming it and what it takes; fine when there is none. An empty value is never taken for
// no flag: every option that takes a value refuses it, new ones included, without a check of
// their own.
Status checkEmptyValues(const CLI::App& app);

// Rejects NaN and infinities, which CLI::Range lets through.
CLI::Validator finiteNumber();

// "X,Y,Z" of three finite numbers with |value| <= 100, or the error naming `flag`.
Result<glm::vec3> parseVec3(const std::string& flag, const std::string& text);
// "WxH" with 1 <= W, H <= maxSide into `width` and `height` (untouched on an error).
Status parseSize(const std::string& text, int maxSide, int& width, int& height);
// "N,N,..." of plant counts in [1, kMaxPlants] (frond bench --plants), at least one.
Result<std::vector<int>> parsePlantCounts(const std::string& text);

}  // namespace frond::app
