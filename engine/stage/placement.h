// Where the plants of a field stand: a jittered grid or a blue-noise (Poisson-disk) scatter,
// each plant turned and scaled, and each variant set down by its own footprint rather than by
// its model's origin. Pure math, no Vulkan; runs once when a stage is built (it allocates).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "engine/plant/plant.h"
#include "engine/scene/scene.h"
#include "engine/stage/ground.h"

namespace frond {

struct PlantPlace {
    glm::vec2 position{0.0f};  // metres, world x and z of the plant's footprint
    float yaw = 0.0f;          // radians about +Y
    float scale = 1.0f;
    uint32_t variant = 0;      // of the field's variants (a species' run of them, with species)
    uint32_t species = 0;      // of field.species; 0 without
};

// The field's field.plants places, deterministic in field.seed. `spacing` (m, > 0 and finite)
// is the grid's pitch or the scatter's minimum distance between plants; `variants` >= 1. One
// plant stands at the origin unturned and unscaled, whatever the layout.
std::vector<PlantPlace> placeField(const FieldDef& field, float spacing, uint32_t variants);

// A scatter thinned by the field's limits (fieldHasLimits: density, slope_max_degrees,
// height_range) on the ground it stands on. Without limits, or on a grid: placeField, and no
// ground (the caller builds it about the laid-out field). With them, the ground comes first:
// ground.size's, or one about each square the scatter tries (plantWidth, m, its margin, as
// the stage's); a candidate point is kept with probability the density map's value there
// (stretched over the ground's square, or the tried square without a ground), and dropped off
// the ground, on ground steeper than slope_max_degrees (groundSlopeDegrees) or outside
// height_range. The square grows by tenths until `plants` are kept, up to the ground's own
// square or kMaxScatterGrowth times the side; short of that the rest take the dropped points
// nearest the centre. Plant 0 is then the kept point nearest the centre, not the origin.
struct FieldPlaces {
    std::vector<PlantPlace> places;
    Ground ground;  // present only when built here
};
FieldPlaces placeFieldOnGround(const FieldDef& field, const GroundDef& ground, float spacing, uint32_t variants,
                               float plantWidth);
inline constexpr float kMaxScatterGrowth = 40.0f;

// A species of a mixed field as the placement sees it (field.species, its meshes built): its
// weight, its spacing in metres (> 0: the species' own, or from its plant's width), its scale
// range and its run of the stage's variants.
struct SpeciesPlacing {
    float weight = 1.0f;
    float spacing = 0.1f;
    float scaleLo = 1.0f, scaleHi = 1.0f;
    uint32_t firstVariant = 0, variants = 1;
};

// How many of `plants` each species takes: plants * weight / sum, rounded by largest remainder
// (ties to the earlier species), so the counts sum to `plants` and each is within 1 of its share.
std::vector<int> speciesCounts(std::span<const SpeciesPlacing> species, int plants);

// Plants of two different species stand at least this times the smaller of their spacings
// apart: half a spacing keeps a small plant's stem out of a larger one's and lets a meadow's
// species interleave (a daisy among the grass), where a whole spacing would make each species
// hold the other off like its own.
inline constexpr float kSpeciesCross = 0.5f;

// A mixed field (field.species): each species scattered as blue noise over one square, the
// sparsest first, at the larger of its spacing and the spacing that spreads its count over the
// square the densest species needs (so every species covers the field, not a square of its
// own), no two of one species closer than its spacing and no two of different species closer
// than kSpeciesCross times the smaller spacing; each species cut to its count nearest the
// centre. The field's density, slope and height limits thin every species as placeFieldOnGround
// does (the ground built here when they apply), the square growing by tenths until every
// species has its count. Each plant turned in field.yaw_degrees and scaled in its species'
// range, its variant drawn among its species'; all deterministic in field.seed. Plant 0 is the
// plant nearest the centre; a field of one plant is one plant of the heaviest species at the
// origin, unturned and unscaled.
FieldPlaces placeSpecies(const FieldDef& field, const GroundDef& ground, std::span<const SpeciesPlacing> species,
                         float plantWidth);

// The ground's slope at (x, z) in degrees from level: central differences of groundHeight a
// ground cell (size / cells) either way, the width over which a plant's footprint meets it.
float groundSlopeDegrees(const Ground& ground, float x, float z);

// Blue-noise points in the square [-side/2, side/2]^2, no two closer than `spacing`, every
// point of the square within kScatterCover * spacing of one (Bridson's algorithm from the
// centre, then a sweep that fills what it left). Appends to `out` (cleared first).
void scatterSquare(float side, float spacing, uint64_t seed, std::vector<glm::vec2>& out);

// Every point of scatterSquare's square lies within this many spacings of a point: the sweep
// leaves no point of its lattice (pitch spacing / 2) a spacing or more from one, and any
// point is within half the lattice's diagonal, spacing / (2 sqrt 2), of a lattice point.
inline constexpr float kScatterCover = 1.0f + 0.35355339f;

// Points a Poisson-disk packing holds per square spacing: the side a scatter of n plants
// starts with is spacing * sqrt(n / kScatterDensity), grown by a tenth until n fit.
inline constexpr float kScatterDensity = 0.6f;
float scatterSide(int plants, float spacing);

// Where a mesh meets the ground, in model space: x and z the centre of the bounds of the
// vertices of the parts it stands on (those that hang from the plant's anchor, Part::parent
// < 0, and are not leaves: a pot, a base, stems from the ground; every vertex when it has
// none) within kFootprintSlab of the plant's height above their lowest point (a pot's base, the
// stems' root rings); y the mesh's lowest point. (0, 0, 0) for the generated plant.
inline constexpr float kFootprintSlab = 0.05f;
glm::vec3 meshFootprint(const PlantMesh& mesh);

// Model to world: the footprint moved to (position.x, 0, position.y), turned and scaled
// about it.
glm::mat4 placementMatrix(const PlantPlace& place, glm::vec3 footprint);

}  // namespace frond
