#include "engine/image/png_writer.h"

#include <algorithm>

namespace frond {

PngWriter::PngWriter(size_t depth) : jobs_(std::max<size_t>(1, depth)) {
    thread_ = std::thread([this] { work(); });
}

PngWriter::~PngWriter() {
    (void)finish();
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

bool PngWriter::push(const std::string& path, uint32_t width, uint32_t height,
                     std::span<const uint8_t> pixels) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return count_ < jobs_.size() || !error_.empty(); });
    if (!error_.empty()) return false;
    Job& job = jobs_[(head_ + count_) % jobs_.size()];
    lock.unlock();  // the writer touches only jobs it was handed: this one is free
    job.path = path;
    job.image.width = width;
    job.image.height = height;
    job.image.pixels.assign(pixels.begin(), pixels.end());
    lock.lock();
    ++count_;
    changed_.notify_all();
    return true;
}

PendingFiles PngWriter::takeFiles() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return count_ == 0; });
    return std::move(files_);
}

int PngWriter::written() {
    std::lock_guard lock(mutex_);
    return written_;
}

Result<int> PngWriter::finish() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return count_ == 0; });
    if (!error_.empty()) return Error{error_};
    return written_;
}

void PngWriter::work() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [&] { return count_ > 0 || quit_; });
        if (count_ == 0) return;  // quit, and nothing left
        Job& job = jobs_[head_];
        const bool failed = !error_.empty();
        lock.unlock();
        Result<PendingFile> ok = failed ? Result<PendingFile>(PendingFile{}) : writePngTemporary(job.path, job.image);
        lock.lock();
        if (!failed && ok) {
            files_.add(std::move(*ok));
            ++written_;
        } else if (!failed) {
            error_ = ok.error();
            files_.discard();  // none of this run's frames is left
        }
        head_ = (head_ + 1) % jobs_.size();
        --count_;
        changed_.notify_all();
    }
}

}  // namespace frond
