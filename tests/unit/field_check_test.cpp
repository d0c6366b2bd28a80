// A stage asks its FieldCheck (engine/stage/stage.h) about the whole field before it allocates
// the field's arrays, so that a field a device cannot draw (gpu::requireFieldOnDevice) is
// refused in the time it takes to cut a few variants, however many plants it has.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "engine/base/memory.h"
#include "engine/model/model.h"
#include "engine/stage/stage.h"

namespace frond {
namespace {

TEST(FieldCheck, IsAskedOnceWithTheFieldsPlantsAndSegments) {
    Scene scene = defaultScene();
    scene.field.plants = 30;
    std::vector<std::pair<uint64_t, uint64_t>> asked;
    const Stage stage = createStage(scene, [&](uint64_t plants, uint64_t segments) { asked.push_back({plants, segments}); });
    ASSERT_EQ(asked.size(), 1u);
    EXPECT_EQ(asked[0].first, 30u);
    EXPECT_EQ(asked[0].second, stage.matrices.size());
}

// The largest documented field, refused by its check: createStage throws before the field's
// arrays exist (a field of 100,000 plants would take about 15 GB and a minute to build).
TEST(FieldCheck, ARefusalThrowsBeforeTheFieldIsBuilt) {
    Scene scene = defaultScene();
    scene.field.plants = kMaxPlants;
    uint64_t askedSegments = 0;
    const FieldCheck refuse = [&](uint64_t, uint64_t segments) {
        askedSegments = segments;
        throw OutOfMemory("the test's device holds no field");
    };
    EXPECT_THROW(createStage(scene, refuse), OutOfMemory);
    EXPECT_GT(askedSegments, uint64_t(kMaxPlants) * 100);  // the whole field, not a variant
}

TEST(FieldCheck, ModelStagesAskToo) {
    Scene scene = defaultScene();
    scene.field.plants = 4;
    const Stage generated = createStage(scene);  // a model stage of the generated plant's mesh
    auto model = std::make_shared<ModelMesh>();
    model->plant = generated.variants[0].mesh;
    int asked = 0;
    (void)createModelStage(scene, model, [&](uint64_t plants, uint64_t) { asked += plants == 4 ? 1 : 100; });
    EXPECT_EQ(asked, 1);
}

}  // namespace
}  // namespace frond
