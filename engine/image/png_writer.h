// Writes frames as PNG files on a thread of its own, in the order they were pushed, so that
// encoding overlaps the rendering of the next frames. Each goes to a temporary beside its path
// (writePngTemporary) and stays there until the caller commits them all (takeFiles): a run
// that fails or is interrupted puts none of its frames in place.
// At most `depth` frames wait: push blocks while all are taken, so memory stays bounded, and
// the frames' buffers are reused (nothing is allocated per frame once each has been filled).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "engine/image/image.h"

namespace frond {

class PngWriter {
public:
    explicit PngWriter(size_t depth = 3);
    ~PngWriter();  // waits for the queued frames, as finish() does
    PngWriter(const PngWriter&) = delete;
    PngWriter& operator=(const PngWriter&) = delete;

    // Copies `pixels` (width * height RGBA8, rows top to bottom) and queues them for `path`.
    // Blocks while `depth` frames wait. False once a write has failed: from then on nothing is
    // queued, and the frames still waiting are dropped unwritten.
    bool push(const std::string& path, uint32_t width, uint32_t height, std::span<const uint8_t> pixels);

    // Waits until every queued frame is written (or dropped after a failure). The number of
    // files written, or the first failure's error (which names the file); after a failure no
    // temporary is left.
    Result<int> finish();

    // After finish(): the temporaries written, in push order, for the caller to commit; those
    // not taken are removed when the writer is destroyed.
    PendingFiles takeFiles();

    // The files written so far: after a failure, the index (in push order) of the one that failed.
    int written();

private:
    struct Job {
        std::string path;
        ImageRgba image;
    };
    void work();

    std::vector<Job> jobs_;  // a ring of depth entries
    size_t head_ = 0, count_ = 0;
    int written_ = 0;
    PendingFiles files_;
    bool quit_ = false;
    std::string error_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::thread thread_;
};

}  // namespace frond
