// A fixed set of worker threads that split index ranges: parallelFor(n, fn) runs fn(begin, end)
// on disjoint chunks of [0, n) on every worker and the calling thread, and returns when all are
// done. Nothing is allocated per call, so frame loops may use it. One caller at a time.
#pragma once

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

    // fn(begin, end) for chunks of [0, count); chunk i of size() goes to thread i (0: caller).
    template <class Fn>
    void parallelFor(size_t count, Fn& fn) {
        if (workers_.empty() || count < 2) {
            fn(size_t(0), count);
            return;
        }
        {
            std::lock_guard lock(mutex_);
            job_ = &fn;
            run_ = [](void* f, size_t b, size_t e) { (*static_cast<Fn*>(f))(b, e); };
            count_ = count;
            pending_ = workers_.size();
            ++generation_;
        }
        wake_.notify_all();
        fn(size_t(0), count / size());
        std::unique_lock lock(mutex_);
        done_.wait(lock, [this] { return pending_ == 0; });
    }

private:
    void work(unsigned index) {
        size_t seen = 0;
        for (;;) {
            void* job;
            void (*run)(void*, size_t, size_t);
            size_t count;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
                if (quit_) return;
                seen = generation_;
                job = job_;
                run = run_;
                count = count_;
            }
            const size_t n = size();
            run(job, count * index / n, count * (index + 1) / n);
            std::lock_guard lock(mutex_);
            if (--pending_ == 0) done_.notify_one();
        }
    }

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    void* job_ = nullptr;
    void (*run_)(void*, size_t, size_t) = nullptr;
    size_t count_ = 0, pending_ = 0, generation_ = 0;
    bool quit_ = false;
};

}  // namespace frond
