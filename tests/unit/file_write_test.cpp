// engine/base/file.h as a hostile machine meets it: targets that are links, devices, FIFOs or
// directories, a disk that fills mid-write, a set of files one of which cannot go into place,
// an interrupt before the rename. Each case checks what is left on disk, not only the error.
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include "engine/base/file.h"
#include "engine/base/interrupt.h"
#include "engine/base/memory.h"
#include "model_builder.h"

namespace frond {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The temporaries (PATH.XXXXXX.tmp) left in `dir`.
std::vector<std::string> temporariesIn(const fs::path& dir) {
    std::vector<std::string> found;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".tmp") found.push_back(e.path().filename().string());
    return found;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A file-size limit of `bytes` for this process with SIGXFSZ ignored, so that a write past it
// fails with EFBIG as on a full disk; both restored when it goes.
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        getrlimit(RLIMIT_FSIZE, &old_);
        oldHandler_ = std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit = old_;
        limit.rlim_cur = bytes;
        ok_ = setrlimit(RLIMIT_FSIZE, &limit) == 0;
    }
    ~FileSizeLimit() {
        setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, oldHandler_);
    }
    bool ok() const { return ok_; }

private:
    rlimit old_{};
    void (*oldHandler_)(int) = SIG_DFL;
    bool ok_ = false;
};

// An interrupt asked for while it lives, cleared after.
struct InterruptRequested {
    explicit InterruptRequested(int signal) { requestInterrupt(signal); }
    ~InterruptRequested() { requestInterrupt(0); }
};

TEST(FileWrite, AnAbsentPathOrARegularFileMayBeWritten) {
    const fs::path dir = test::testDirectory();
    EXPECT_TRUE(checkOutputPath((dir / "absent.csv").string()));
    writeText(dir / "regular.csv", "old");
    EXPECT_TRUE(checkOutputPath((dir / "regular.csv").string()));
}

TEST(FileWrite, ASymbolicLinkIsRefusedByName) {
    const fs::path dir = test::testDirectory();
    writeText(dir / "target.csv", "old");
    fs::create_symlink(dir / "target.csv", dir / "link.csv");
    Status refused = checkOutputPath((dir / "link.csv").string());
    ASSERT_FALSE(refused);
    EXPECT_TRUE(contains(refused.error(), (dir / "link.csv").string())) << refused.error();
    EXPECT_TRUE(contains(refused.error(), "symbolic link")) << refused.error();
    // A dangling link is refused too: it is not an absent path.
    fs::create_symlink(dir / "nowhere.csv", dir / "dangling.csv");
    EXPECT_FALSE(checkOutputPath((dir / "dangling.csv").string()));
}

TEST(FileWrite, ADirectoryIsRefusedByName) {
    const fs::path dir = test::testDirectory();
    fs::create_directory(dir / "frame.png");
    Status refused = checkOutputPath((dir / "frame.png").string());
    ASSERT_FALSE(refused);
    EXPECT_TRUE(contains(refused.error(), (dir / "frame.png").string())) << refused.error();
    EXPECT_TRUE(contains(refused.error(), "a directory")) << refused.error();
}

TEST(FileWrite, AFifoIsRefusedByName) {
    const fs::path dir = test::testDirectory();
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0) << std::strerror(errno);
    Status refused = checkOutputPath((dir / "pipe").string());
    ASSERT_FALSE(refused);
    EXPECT_TRUE(contains(refused.error(), (dir / "pipe").string())) << refused.error();
    EXPECT_TRUE(contains(refused.error(), "a FIFO")) << refused.error();
}

TEST(FileWrite, ACharacterDeviceIsRefusedByName) {
    for (const char* device : {"/dev/null", "/dev/full"}) {
        Status refused = checkOutputPath(device);
        ASSERT_FALSE(refused) << device;
        EXPECT_TRUE(contains(refused.error(), device)) << refused.error();
        EXPECT_TRUE(contains(refused.error(), "a character device")) << refused.error();
    }
}

TEST(FileWrite, WritingThroughALinkIsRefusedAndLeavesLinkAndTargetAsTheyWere) {
    const fs::path dir = test::testDirectory();
    writeText(dir / "target.csv", "old");
    fs::create_symlink(dir / "target.csv", dir / "link.csv");
    Status ok = writeFileAtomically((dir / "link.csv").string(), "new");
    ASSERT_FALSE(ok);
    EXPECT_TRUE(contains(ok.error(), (dir / "link.csv").string())) << ok.error();
    ASSERT_TRUE(fs::is_symlink(dir / "link.csv"));
    EXPECT_EQ(fs::read_symlink(dir / "link.csv"), dir / "target.csv");
    EXPECT_EQ(readText(dir / "target.csv"), "old");
    EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(FileWrite, WritingToDevFullIsRefusedAndLeavesTheDevice) {
    Status ok = writeFileAtomically("/dev/full", "bytes");
    ASSERT_FALSE(ok);
    EXPECT_TRUE(contains(ok.error(), "/dev/full")) << ok.error();
    struct stat st {};
    ASSERT_EQ(::lstat("/dev/full", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/full was replaced";
    for (const std::string& name : temporariesIn("/dev")) EXPECT_NE(name.rfind("full.", 0), 0u) << name;
}

TEST(FileWrite, ADiskThatFillsMidWriteFailsNamingThePathAndKeepsTheOldFile) {
    const fs::path dir = test::testDirectory();
    const fs::path path = dir / "trace.csv";
    writeText(path, "old contents\n");
    const std::string bytes(64 * 1024, 'x');
    Status ok;
    {
        FileSizeLimit limit(4096);  // the first 4 KB go, the next write fails with EFBIG
        ASSERT_TRUE(limit.ok()) << std::strerror(errno);
        ok = writeFileAtomically(path.string(), bytes);
    }
    ASSERT_FALSE(ok) << "a write past the file size limit was not noticed";
    EXPECT_TRUE(contains(ok.error(), path.string())) << ok.error();
    EXPECT_TRUE(contains(ok.error(), std::strerror(EFBIG))) << ok.error();
    EXPECT_EQ(readText(path), "old contents\n");
    EXPECT_TRUE(temporariesIn(dir).empty());
    // With the limit gone the same write succeeds: it was the limit that failed it.
    ASSERT_TRUE(writeFileAtomically(path.string(), bytes));
    EXPECT_EQ(readText(path), bytes);
    EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(FileWrite, PendingFilesGoIntoPlaceTogether) {
    const fs::path dir = test::testDirectory();
    PendingFiles pending;
    for (const char* name : {"a.csv", "b.svg"}) {
        Result<PendingFile> file = writeTemporaryFile((dir / name).string(), name);
        ASSERT_TRUE(file) << file.error();
        pending.add(std::move(*file));
    }
    EXPECT_FALSE(fs::exists(dir / "a.csv")) << "a pending file is in place before the commit";
    Status ok = pending.commit();
    ASSERT_TRUE(ok) << ok.error();
    EXPECT_EQ(readText(dir / "a.csv"), "a.csv");
    EXPECT_EQ(readText(dir / "b.svg"), "b.svg");
    EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(FileWrite, PendingFilesWithOneBadTargetPutNoneInPlace) {
    const fs::path dir = test::testDirectory();
    writeText(dir / "a.csv", "old a");
    PendingFiles pending;
    for (const char* name : {"a.csv", "b.svg"}) {
        Result<PendingFile> file = writeTemporaryFile((dir / name).string(), "new");
        ASSERT_TRUE(file) << file.error();
        pending.add(std::move(*file));
    }
    fs::create_directory(dir / "b.svg");  // takes the second file's place after it was written
    Status ok = pending.commit();
    ASSERT_FALSE(ok);
    EXPECT_TRUE(contains(ok.error(), (dir / "b.svg").string())) << ok.error();
    EXPECT_EQ(readText(dir / "a.csv"), "old a") << "the first file went into place without the second";
    EXPECT_TRUE(fs::is_directory(dir / "b.svg"));
    EXPECT_TRUE(temporariesIn(dir).empty());
    EXPECT_EQ(pending.size(), 0u);
}

TEST(FileWrite, PendingFilesNotCommittedAreDiscardedWhenDestroyed) {
    const fs::path dir = test::testDirectory();
    {
        PendingFiles pending;
        Result<PendingFile> file = writeTemporaryFile((dir / "frame.png").string(), "pixels");
        ASSERT_TRUE(file) << file.error();
        pending.add(std::move(*file));
        EXPECT_EQ(temporariesIn(dir).size(), 1u);
    }
    EXPECT_TRUE(fs::is_empty(dir)) << "a discarded file or its temporary was left";
}

TEST(FileWrite, AnInterruptBeforeTheRenameLeavesTheTargetAsItWas) {
    const fs::path dir = test::testDirectory();
    const fs::path path = dir / "plant.glb";
    writeText(path, "old");
    Result<PendingFile> file = writeTemporaryFile(path.string(), "new");
    ASSERT_TRUE(file) << file.error();
    Status ok;
    {
        InterruptRequested interrupt(SIGINT);
        ok = commitFile(*file);
    }
    ASSERT_FALSE(ok);
    EXPECT_TRUE(contains(ok.error(), path.string())) << ok.error();
    EXPECT_TRUE(contains(ok.error(), "interrupted")) << ok.error();
    EXPECT_EQ(readText(path), "old");
    EXPECT_TRUE(temporariesIn(dir).empty());
}

TEST(FileWrite, CreatedDirectoriesAndOnlyThoseAreRemoved) {
    const fs::path dir = test::testDirectory();
    fs::create_directory(dir / "kept");
    const fs::path out = dir / "kept" / "made" / "frames";
    Result<std::string> created = createOutputDirectory(out.string());
    ASSERT_TRUE(created) << created.error();
    EXPECT_EQ(fs::path(*created), dir / "kept" / "made");
    EXPECT_TRUE(fs::is_directory(out));
    removeCreatedDirectories(out.string(), *created);
    EXPECT_FALSE(fs::exists(dir / "kept" / "made"));
    EXPECT_TRUE(fs::is_directory(dir / "kept")) << "a directory that was there before was removed";
}

TEST(FileWrite, AnExistingOutputDirectoryIsNotRemoved) {
    const fs::path dir = test::testDirectory();
    const fs::path out = dir / "frames";
    fs::create_directory(out);
    Result<std::string> created = createOutputDirectory(out.string());
    ASSERT_TRUE(created) << created.error();
    EXPECT_TRUE(created->empty()) << *created;
    removeCreatedDirectories(out.string(), *created);
    EXPECT_TRUE(fs::is_directory(out));
}

TEST(FileWrite, ACreatedDirectoryThatIsNotEmptyIsKept) {
    const fs::path dir = test::testDirectory();
    const fs::path out = dir / "made" / "frames";
    Result<std::string> created = createOutputDirectory(out.string());
    ASSERT_TRUE(created) << created.error();
    writeText(out / "someone_elses.txt", "kept");
    removeCreatedDirectories(out.string(), *created);
    EXPECT_EQ(readText(out / "someone_elses.txt"), "kept");
}

TEST(FileWrite, AnOutputDirectoryInPlaceOfAFileIsRefused) {
    const fs::path dir = test::testDirectory();
    writeText(dir / "frames", "a file");
    Result<std::string> created = createOutputDirectory((dir / "frames").string());
    ASSERT_FALSE(created);
    EXPECT_TRUE(contains(created.error(), (dir / "frames").string())) << created.error();
    EXPECT_EQ(readText(dir / "frames"), "a file");
}

TEST(RequireMemory, MoreThanTheMachineHasThrowsOutOfMemoryNamingTheRequest) {
    try {
        requireMemory(UINT64_MAX / 2, "x");
        FAIL() << "requireMemory let 8 EB through";
    } catch (const OutOfMemory& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("x needs about", 0), 0u) << what;
        EXPECT_TRUE(contains(what, " available")) << what;
    }
}

TEST(RequireMemory, WhatFitsIsLetThrough) { EXPECT_NO_THROW(requireMemory(1024, "a kilobyte")); }

}  // namespace
}  // namespace frond
