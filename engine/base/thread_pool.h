// A fixed set of worker threads that share out index ranges. parallelFor(n, fn) runs
// fn(begin, end) over chunks of [0, n) that the workers and the calling thread take from a
// shared counter until none are left, so a thread that finishes early takes more (a field's
// batches are not all alike: a partly filled batch, a variant with more segments). The split
// never changes a result, only who computes it. onEveryThread(fn) runs fn(i) exactly once on
// each thread i (0: the caller). Nothing is allocated per call, so frame loops may use it.
// One caller at a time.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>
#include <vector>

namespace frond {

class ThreadPool {
public:
    // threads: total threads including the caller's; 0 means one per hardware thread.
    explicit ThreadPool(unsigned threads = 0) {
        if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
        for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
    }
    ~ThreadPool() {
        {
            std::lock_guard lock(mutex_);
            quit_ = true;
        }
        wake_.notify_all();
        for (std::thread& t : workers_) t.join();
    }
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return unsigned(workers_.size()) + 1; }

    // fn(begin, end) for chunks of `grain` items of [0, count) (the last may be shorter);
    // grain 0: about four chunks a thread.
    template <class Fn>
    void parallelFor(size_t count, Fn& fn, size_t grain = 0) {
        if (workers_.empty() || count < 2) {
            if (count > 0) fn(size_t(0), count);
            return;
        }
        if (grain == 0) grain = std::max<size_t>(1, count / (size_t(size()) * 4));
        start(&fn, [](void* f, size_t b, size_t e) { (*static_cast<Fn*>(f))(b, e); }, count, grain, false);
        takeChunks();
        finish();
    }

    // fn(i) once on each thread i of size(), the caller being 0.
    template <class Fn>
    void onEveryThread(Fn& fn) {
        if (workers_.empty()) {
            fn(size_t(0));
            return;
        }
        start(&fn, [](void* f, size_t b, size_t) { (*static_cast<Fn*>(f))(b); }, size(), 1, true);
        fn(size_t(0));
        finish();
    }

private:
    void start(void* job, void (*run)(void*, size_t, size_t), size_t count, size_t grain, bool perThread) {
        {
            std::lock_guard lock(mutex_);
            job_ = job;
            run_ = run;
            count_ = count;
            grain_ = grain;
            perThread_ = perThread;
            next_.store(0, std::memory_order_relaxed);
            pending_ = workers_.size();
            ++generation_;
        }
        wake_.notify_all();
    }

    void takeChunks() {
        for (;;) {
            const size_t begin = next_.fetch_add(grain_, std::memory_order_relaxed);
            if (begin >= count_) return;
            run_(job_, begin, std::min(count_, begin + grain_));
        }
    }

    void finish() {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [this] { return pending_ == 0; });
    }

    void work(unsigned index) {
        size_t seen = 0;
        for (;;) {
            bool perThread;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
                if (quit_) return;
                seen = generation_;
                perThread = perThread_;
            }
            if (perThread) run_(job_, index, index + 1);
            else takeChunks();
            std::lock_guard lock(mutex_);
            if (--pending_ == 0) done_.notify_one();
        }
    }

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    // Written under mutex_ before a generation starts and read only after it is seen.
    void* job_ = nullptr;
    void (*run_)(void*, size_t, size_t) = nullptr;
    size_t count_ = 0, grain_ = 1, pending_ = 0, generation_ = 0;
    bool perThread_ = false;
    std::atomic<size_t> next_{0};
    bool quit_ = false;
};

}  // namespace frond
