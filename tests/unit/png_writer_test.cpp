#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "engine/image/png_writer.h"

namespace frond {
namespace {

std::filesystem::path freshDirectory(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// A 4x2 image whose every channel holds `value`: frame f is told apart by its value.
std::vector<uint8_t> frameOf(uint8_t value) { return std::vector<uint8_t>(4 * 2 * 4, value); }

TEST(PngWriter, WritesEveryFrameToItsOwnFileInOrder) {
    const std::filesystem::path dir = freshDirectory("frond_png_writer_order");
    constexpr int kFrames = 12;  // four times the queue's depth, so push must wait and reuse
    {
        PngWriter writer(3);
        for (int f = 0; f < kFrames; ++f) {
            const std::vector<uint8_t> pixels = frameOf(uint8_t(10 * f));
            ASSERT_TRUE(writer.push((dir / ("frame_" + std::to_string(f) + ".png")).string(), 4, 2, pixels));
        }
        Result<int> written = writer.finish();
        ASSERT_TRUE(written) << written.error();
        EXPECT_EQ(*written, kFrames);
        Status committed = writer.takeFiles().commit();
        ASSERT_TRUE(committed) << committed.error();
    }
    // Each file holds the pixels pushed for it, so no buffer of the ring was overwritten early;
    // and the files were written in push order (a file's time is not before its predecessor's).
    std::filesystem::file_time_type previous = std::filesystem::file_time_type::min();
    for (int f = 0; f < kFrames; ++f) {
        const std::filesystem::path path = dir / ("frame_" + std::to_string(f) + ".png");
        Result<ImageRgba> image = readPng(path.string());
        ASSERT_TRUE(image) << image.error();
        EXPECT_EQ(image->pixels, frameOf(uint8_t(10 * f))) << path;
        const std::filesystem::file_time_type written = std::filesystem::last_write_time(path);
        EXPECT_GE(written, previous) << path << " was written before the frame pushed ahead of it";
        previous = written;
    }
    std::filesystem::remove_all(dir);
}

TEST(PngWriter, AFailedWriteIsReportedAndLeavesNoFile) {
    const std::filesystem::path dir = freshDirectory("frond_png_writer_fails");
    const std::filesystem::path gone = dir / "no-such-dir";
    PngWriter writer(2);
    bool refused = false;
    for (int f = 0; f < 8 && !refused; ++f)
        refused = !writer.push((gone / ("frame_" + std::to_string(f) + ".png")).string(), 4, 2, frameOf(1));
    Result<int> written = writer.finish();
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().find("no-such-dir"), std::string::npos) << written.error();
    EXPECT_FALSE(writer.push((dir / "after.png").string(), 4, 2, frameOf(1)))
        << "a writer that failed must not write further frames";
    (void)writer.finish();
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "left a file (or a .tmp) behind";
    std::filesystem::remove_all(dir);
}

TEST(PngWriter, AWriteThatCannotBeRenamedIntoPlaceLeavesNoTemporaryFile) {
    // The file is encoded (to frame.png.tmp) but cannot replace what holds its name: a
    // directory that is not empty.
    const std::filesystem::path dir = freshDirectory("frond_png_writer_rename");
    std::filesystem::create_directories(dir / "frame.png" / "occupied");
    PngWriter writer(2);
    ASSERT_TRUE(writer.push((dir / "frame.png").string(), 4, 2, frameOf(1)));
    Result<int> written = writer.finish();
    ASSERT_FALSE(written);
    EXPECT_NE(written.error().find("frame.png"), std::string::npos) << written.error();
    for (const std::filesystem::directory_entry& e : std::filesystem::directory_iterator(dir))
        EXPECT_NE(e.path().extension(), ".tmp") << "the temporary file was left behind: " << e.path();
    EXPECT_TRUE(std::filesystem::is_directory(dir / "frame.png" / "occupied"));
    std::filesystem::remove_all(dir);
}

TEST(PngWriter, FramesNotTakenAndCommittedAreNotLeftInPlace) {
    // A run that fails or is interrupted after its frames were encoded never takes them: the
    // writer going leaves neither the frames nor their temporaries.
    const std::filesystem::path dir = freshDirectory("frond_png_writer_not_taken");
    {
        PngWriter writer(2);
        for (int f = 0; f < 4; ++f)
            ASSERT_TRUE(writer.push((dir / ("frame_" + std::to_string(f) + ".png")).string(), 4, 2, frameOf(1)));
        Result<int> written = writer.finish();
        ASSERT_TRUE(written) << written.error();
        EXPECT_EQ(*written, 4);
        EXPECT_FALSE(std::filesystem::exists(dir / "frame_0.png")) << "a frame is in place before the commit";
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "left a frame (or a .tmp) behind";
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace frond
