#include "engine/app/flags.h"

#include <cmath>
#include <sstream>

#include <CLI/CLI.hpp>

#include "engine/sim/batch.h"

namespace frond::app {

CLI::Validator finiteNumber() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            try {
                size_t end = 0;
                const double v = std::stod(text, &end);
                if (end == text.size() && std::isfinite(v)) return {};
            } catch (const std::exception&) {
            }
            return "expected a finite number, got " + text;
        },
        "FINITE");
}

Status checkEmptyValues(const CLI::App& app) {
    for (const CLI::Option* opt : app.get_options()) {
        if (opt->get_type_size_max() == 0) continue;  // a flag: it takes no value
        for (const std::string& value : opt->results()) {
            if (!value.empty()) continue;
            std::string takes = opt->get_option_text();
            if (takes.empty()) takes = opt->get_type_name();
            if (takes.rfind("TEXT:", 0) == 0) takes = takes.substr(5);  // TEXT:{a,b}: the choices
            return Error{opt->get_name() + ": empty value" +
                         (takes.empty() ? std::string() : " (expected " + takes + ")")};
        }
    }
    return {};
}

Result<glm::vec3> parseVec3(const std::string& flag, const std::string& text) {
    const Error bad{flag + " " + text + ": expected X,Y,Z of three finite numbers (for example 0.8,0,0)"};
    glm::vec3 out(0.0f);
    size_t at = 0;
    for (int i = 0; i < 3; ++i) {
        const size_t comma = text.find(',', at);
        if ((i < 2) != (comma != std::string::npos)) return bad;
        const std::string part = text.substr(at, i < 2 ? comma - at : std::string::npos);
        try {
            size_t end = 0;
            const double v = std::stod(part, &end);
            if (end != part.size() || !std::isfinite(v) || std::abs(v) > 100.0) return bad;
            out[i] = float(v);
        } catch (const std::exception&) {
            return bad;
        }
        at = comma + 1;
    }
    return out;
}

Status parseSize(const std::string& text, int maxSide, int& width, int& height) {
    const size_t x = text.find('x');
    auto bad = [&] {
        return Error{"--size " + text + ": expected WxH with 1 <= W, H <= " + std::to_string(maxSide) +
                     " (for example 1280x720)"};
    };
    if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return bad();
    try {
        size_t endW = 0, endH = 0;
        const long w = std::stol(text.substr(0, x), &endW);
        const long h = std::stol(text.substr(x + 1), &endH);
        if (endW != x || endH != text.size() - x - 1) return bad();
        if (w < 1 || h < 1 || w > maxSide || h > maxSide) return bad();
        width = int(w);
        height = int(h);
    } catch (const std::exception&) {
        return bad();
    }
    return {};
}

Result<std::vector<int>> parsePlantCounts(const std::string& text) {
    std::vector<int> counts;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            size_t end = 0;
            const long n = std::stol(item, &end);
            if (end != item.size() || n < 1 || n > kMaxPlants) throw std::out_of_range(item);
            counts.push_back(int(n));
        } catch (const std::exception&) {
            return Error{"--plants " + text + ": expected a comma-separated list of counts in [1, " +
                         std::to_string(kMaxPlants) + "], got '" + item + "'"};
        }
    }
    if (counts.empty()) return Error{"--plants: expected at least one plant count"};
    return counts;
}

namespace {

std::string joinNames(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

void addSceneGroup(CLI::App& app, SceneFlags& f, unsigned groups) {
    if (groups & kSceneFlag)
        app.add_option("--scene", f.scene, "Scene file (JSON; docs/scene-format.md)")->option_text("FILE");
    if (groups & kModelFlag)
        app.add_option("--model", f.model,
                       "Plant from a glTF 2.0 file (.gltf or .glb) or an L-system grammar (.lsys, "
                       "docs/lsystem-format.md; plants/ has examples) instead of the generated one; "
                       "`frond info FILE` shows how it is cut into parts")
            ->option_text("FILE");
    if (groups & kFramesFlag)
        app.add_option("--frames", f.frames, "Number of frames (default: the scene's, 48)")
            ->check(CLI::Range(1, kMaxFrames))->option_text("N");
    if (groups & kFpsFlag)
        app.add_option("--fps", f.fps, "Frames per second of animation time (default: the scene's, 24)")
            ->check(finiteNumber() & CLI::Range(0.1f, 1000.0f))->option_text("F");
    if (groups & kSizeFlag)
        app.add_option("--size", f.size, "Image or window size WxH in pixels (default: the scene's, 1280x720)")
            ->option_text("WxH");
    if (groups & kSegmentsFlag)
        app.add_option("--segments", f.segments, "Segments per stem or leaf (default 20)")
            ->check(CLI::Range(1, kMaxSegments))->option_text("N");
    if (groups & kPlantsFlag)
        app.add_option("--plants", f.plants, "Plants in the field (default: the scene's, 1)")
            ->check(CLI::Range(1, kMaxPlants))->option_text("N");
    if (groups & kSeedFlag)
        app.add_option("--seed", f.seed, "Seed of the generated plant's leaf arrangement, or of a grammar's stochastic rules and "
                       "rand(); plant v of a field takes S + v (default 1)")
            ->check(CLI::Range(int64_t(0), int64_t(2147483647)))->option_text("S");
    if (groups & kSamplesFlag)
        app.add_option("--samples", f.samples,
                       "MSAA samples per pixel: 1, 2, 4 or 8, clamped to the device (default: the "
                       "scene's render.samples, else 4 on a GPU and 1 on a CPU device such as lavapipe, "
                       "where 4 samples cost about 4 times the frame: 1280x720, median fps at 1 and 4 "
                       "samples, 42 and 9 for one plant, 8.7 and 2.3 for ten, measured with frond bench)")
            ->check(CLI::Validator(
                [](std::string& text) -> std::string {
                    if (text == "1" || text == "2" || text == "4" || text == "8") return {};
                    return "expected 1, 2, 4 or 8, got " + text;
                },
                "1|2|4|8"))
            ->option_text("N");
    if (groups & kDrawFlags) {
        app.add_option("--lod", f.lod,
                       "Level of detail: auto (default: each plant at the coarsest of its four levels "
                       "whose largest deviation from the mesh projects to at most --lod-pixels pixels, "
                       "chosen per frame with hysteresis), off or 0 (the meshes as made), 1, 2 or 3 "
                       "(every plant at that level; frond info lists each level's triangles). Default: "
                       "the scene's render.lod")
            ->check(CLI::Validator(
                [](std::string& text) -> std::string {
                    int lod = 0;
                    return parseLod(text, lod) ? std::string() : "expected auto, off, 0, 1, 2 or 3, got " + text;
                },
                "auto|off|0..3"))
            ->option_text("auto|off|0..3");
        app.add_option("--lod-pixels", f.lodPixels,
                       "The screen-space error --lod auto allows: how many pixels a level's largest "
                       "deviation may cover at the plant's distance (default: the scene's "
                       "render.lod_pixels, 1)")
            ->check(finiteNumber() & CLI::Range(0.01f, 1000.0f))->option_text("PX");
        app.add_option("--cull", f.cull,
                       "on (default): plants whose sphere holding every pose lies wholly outside the "
                       "view are not drawn (on the GPU path a compute pass culls and writes indirect "
                       "draws); off: every plant is drawn. Default: the scene's render.cull")
            ->check(CLI::IsMember({"on", "off"}))->option_text("on|off");
        app.add_option("--shadows", f.shadows,
                       "on: the sun casts the plants' shadows on the ground and on each other (a shadow map "
                       "drawn from the sun each frame, one level of detail coarser, far plants as their cards "
                       "with --impostors on), and the leaves take "
                       "the sky's light and glow lit from behind; off: one sun without shadows. Default: "
                       "the scene's render.shadows, else on with a ground")
            ->check(CLI::IsMember({"on", "off"}))->option_text("on|off");
        app.add_option("--impostors", f.impostors,
                       "on: each plant variant is baked at load into a few textured cards seen from four "
                       "sides, and with --lod auto on the GPU path a far plant is drawn as its cards, "
                       "swaying with its stem, fading in by dither as the cards' error nears --impostor-pixels; "
                       "off: meshes only. Default: the scene's render.impostors, else off")
            ->check(CLI::IsMember({"on", "off"}))->option_text("on|off");
        app.add_option("--impostor-pixels", f.impostorPixels,
                       "The screen-space error --impostors on allows: how many pixels the depth a plant's "
                       "cards flatten may cover (it fades in from 1.5 times that). Default: the scene's "
                       "render.impostor_pixels, 2")
            ->check(finiteNumber() & CLI::Range(0.01f, 1000.0f))->option_text("PX");
        app.add_flag("--wind-arrows", f.windArrows,
                     "Draw the wind as arrows over the field: a 24 x 24 grid a little above the ground, "
                     "each the wind at its place and time, longer and redder in a gust (frond view: "
                     "the B key toggles them)");
    }
    if (groups & kSimFlag)
        app.add_option("--sim", f.sim,
                       "Which implementation steps the motion model: cpu (default: plants of one "
                       "variant stepped together in SIMD lanes), gpu (a compute shader on the "
                       "device, feeding the skinning shader in the same submission), scalar (the "
                       "reference stepSim, one segment at a time). Default: the scene's motion.sim")
            ->check(CLI::IsMember({"cpu", "gpu", "scalar"}))->option_text("cpu|gpu|scalar");
    if (groups & kSimFlag)
        app.add_option("--simd", f.simd,
                       "Which instruction set the CPU steps use: best (default) or a slower one this "
                       "CPU also runs (here: " + joinNames(simdTargetNames()) + "), to time what a "
                       "machine without the better one would run; bench reports it as simd_target")
            ->option_text("TARGET");
    if (groups & kPoseFlag)
        app.add_option("--pose", f.pose,
                       "sim: the motion model (default); rest, bend, sway: deterministic test poses "
                       "that need no simulation")
            ->check(CLI::IsMember({"sim", "rest", "bend", "sway"}));
}

void addWindGroup(CLI::App& app, SceneFlags& f) {
    app.add_option("--wind", f.wind,
                   "Wind vector in world space, +Y up (paper 5.1; the paper's Figure 11 uses x from "
                   "0.5 to 1.2). Default: the scene's; without a scene and without wind flags, a "
                   "light randomised breeze of 0.5,0,0.2")
        ->option_text("X,Y,Z");
    app.add_flag("--random-wind", f.randomWind,
                 "Randomise the wind: a seeded random walk of small bounded steps around --wind "
                 "(paper 5.1.1)");
    app.add_option("--cut-at", f.cutAt,
                   "Cut the wind to zero at this time, like a window closing (paper 4.1): "
                   "restoration and oscillation follow")
        ->check(finiteNumber() & CLI::Range(0.0, 1e6))->option_text("SECONDS");
    app.add_option("--wind-seed", f.windSeed, "Seed of the randomised wind (default 1)")
        ->check(CLI::Range(int64_t(0), int64_t(2147483647)))->option_text("S");
}

}  // namespace

void addSceneFlags(CLI::App& app, SceneFlags& f, unsigned groups,
                   const std::vector<std::string>& skinningChoices) {
    addSceneGroup(app, f, groups);
    if (groups & kSkinningFlag) {
        std::string help;
        for (const std::string& choice : skinningChoices) {
            if (!help.empty()) help += "; ";
            help += choice == "gpu"   ? "gpu: segment matrices skin in the vertex shader"
                    : choice == "cpu" ? "cpu: the CPU skins every vertex (the baseline)"
                                      : "static: the unskinned rest mesh";
        }
        app.add_option("--skinning", f.skinning, help)->check(CLI::IsMember(skinningChoices))->capture_default_str();
    }
    if (groups & kWindFlags) addWindGroup(app, f);
    if (groups & kForceFlags) addForceFlags(app, f);
    if (groups & kDeviceFlags) {
        app.add_option("--device", f.device,
                       "Use the Vulkan device whose name contains NAME (default: $FROND_DEVICE, else "
                       "a discrete or integrated GPU if present, else any, lavapipe included)")
            ->option_text("NAME");
        app.add_flag("--validate", f.validate,
                     "Enable VK_LAYER_KHRONOS_validation (also FROND_VALIDATION=1); any warning or "
                     "error makes the command exit 3");
    }
}

bool windFlagsGiven(const SceneFlags& f) {
    return !f.wind.empty() || f.randomWind || f.cutAt >= 0.0 || f.windSeed >= 0;
}

WindDef defaultBreeze(const WindDef& base) {
    WindDef wind = base;
    wind.vector = glm::vec3(0.5f, 0.0f, 0.2f);
    wind.randomised = true;
    return wind;
}

namespace {

Status applyWind(const SceneFlags& f, WindDef& wind) {
    if (!f.wind.empty()) {
        Result<glm::vec3> vector = parseVec3("--wind", f.wind);
        if (!vector) return Error{vector.error()};
        wind.vector = *vector;
    }
    if (f.randomWind) wind.randomised = true;
    if (f.cutAt >= 0.0) wind.cutAt = f.cutAt;
    if (f.windSeed >= 0) wind.seed = uint64_t(f.windSeed);
    return {};
}

PoseKind poseKind(const std::string& name, PoseKind otherwise) {
    if (name == "sim") return PoseKind::Sim;
    if (name == "rest") return PoseKind::Rest;
    if (name == "bend") return PoseKind::Bend;
    if (name == "sway") return PoseKind::Sway;
    return otherwise;
}

}  // namespace

Result<Scene> sceneFromFlags(const SceneFlags& f) {
    Scene scene = defaultScene();
    if (!f.scene.empty()) {
        Result<Scene> loaded = loadScene(f.scene);
        if (!loaded) return Error{loaded.error()};
        scene = *loaded;
    } else if (!windFlagsGiven(f)) {
        scene.wind = defaultBreeze(scene.wind);
    }
    if (!f.model.empty() && !scene.field.species.empty())
        return Error{"--model " + f.model + ": the scene " + f.scene +
                     " mixes species (field.species), each with its own plant; drop --model or the species"};
    if (!f.model.empty()) scene.model.file = f.model;
    if (f.frames != 0) scene.render.frames = f.frames;
    if (f.fps != 0.0f) scene.render.fps = f.fps;
    if (f.segments != 0) scene.segments = f.segments;
    if (f.plants != 0) scene.field.plants = f.plants;
    if (f.samples != 0) scene.render.samples = f.samples;
    if (!f.lod.empty() && !parseLod(f.lod, scene.render.lod))
        return Error{"--lod: expected auto, off, 0, 1, 2 or 3, got " + f.lod};
    if (f.lodPixels != 0.0f) scene.render.lodPixels = f.lodPixels;
    if (!f.cull.empty()) scene.render.cull = f.cull == "on";
    if (!f.shadows.empty()) scene.render.shadows = f.shadows == "on" ? 1 : 0;
    if (!f.impostors.empty()) scene.render.impostors = f.impostors == "on";
    if (f.impostorPixels != 0.0f) scene.render.impostorPixels = f.impostorPixels;
    if (f.windArrows) scene.render.windArrows = true;
    if (f.seed >= 0) scene.plant.seed = uint32_t(f.seed);
    if (!f.size.empty()) {
        if (Status s = parseSize(f.size, kMaxImageSide, scene.render.width, scene.render.height); !s)
            return Error{s.error()};
    }
    if (Status s = applyWind(f, scene.wind); !s) return Error{s.error()};
    if (Status s = applyForceFlags(f, scene.forces); !s) return Error{s.error()};
    scene.pose.kind = poseKind(f.pose, scene.pose.kind);
    if (!f.sim.empty() && !parseSimPath(f.sim, scene.sim)) return Error{"--sim: expected cpu, gpu or scalar, got " + f.sim};
    // Process-wide rather than part of the scene: the instruction set is the machine's, not the plant's.
    if (!f.simd.empty())
        if (Status s = chooseSimdTarget(f.simd); !s) return Error{s.error()};
    return scene;
}

}  // namespace frond::app
