// Memory that a request may take, checked before it is allocated: what the machine has left,
// and the one error a shortfall raises. A field of plants or a frame's buffers that would not
// fit fail with a line saying what was asked, what it needs and what is available, before
// anything of it is allocated, never with an abort when the machine has already run out.
#pragma once

#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <new>
#include <string>
#include <utility>

namespace frond {

// Raised where memory runs short (a request over availableMemory(), a Vulkan allocation that
// returned VK_ERROR_OUT_OF_*_MEMORY); the program's edge (tools/frond/main.cpp) prints what()
// as one line and exits 1. A std::bad_alloc, so that the one catch there holds new's own too.
class OutOfMemory : public std::bad_alloc {
public:
    explicit OutOfMemory(std::string message) : message_(std::move(message)) {}
    const char* what() const noexcept override { return message_.c_str(); }

private:
    std::string message_;
};

namespace detail {

// The number after `key` in a "Key: value" file (/proc/meminfo, /proc/self/status), times
// `unit`; UINT64_MAX when it is not there.
inline uint64_t readField(const char* path, const std::string& key, uint64_t unit) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::stoull(line.substr(key.size())) * unit;
    return std::numeric_limits<uint64_t>::max();
}

// The first number in a one-line file (cgroup v2's memory.max, memory.current); UINT64_MAX
// for "max" or a file that cannot be read.
inline uint64_t readNumber(const char* path) {
    std::ifstream in(path);
    uint64_t v = 0;
    if (in >> v) return v;
    return std::numeric_limits<uint64_t>::max();
}

}  // namespace detail

// Bytes this process may still allocate: /proc/meminfo's MemAvailable, and no more than what an
// address-space limit (RLIMIT_AS, as `ulimit -v` sets it, less VmSize) or the process's
// cgroup v2 limit (memory.max less memory.current) leaves. UINT64_MAX where none of them can be
// read (not Linux).
inline uint64_t availableMemory() {
    uint64_t available = detail::readField("/proc/meminfo", "MemAvailable:", 1024);
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
        const uint64_t used = detail::readField("/proc/self/status", "VmSize:", 1024);
        const uint64_t cap = uint64_t(limit.rlim_cur);
        if (used != std::numeric_limits<uint64_t>::max())
            available = std::min(available, cap > used ? cap - used : 0);
    }
    const uint64_t max = detail::readNumber("/sys/fs/cgroup/memory.max");
    const uint64_t current = detail::readNumber("/sys/fs/cgroup/memory.current");
    if (max != std::numeric_limits<uint64_t>::max() && current != std::numeric_limits<uint64_t>::max())
        available = std::min(available, max > current ? max - current : 0);
    return available;
}

// "1.5 GB", "640 MB", "12 KB": powers of 1024, one decimal from GB up.
inline std::string formatBytes(uint64_t bytes) {
    char text[32];
    const double b = double(bytes);
    if (b >= 1024.0 * 1024 * 1024) std::snprintf(text, sizeof(text), "%.1f GB", b / (1024.0 * 1024 * 1024));
    else if (b >= 1024.0 * 1024) std::snprintf(text, sizeof(text), "%.0f MB", b / (1024.0 * 1024));
    else std::snprintf(text, sizeof(text), "%.0f KB", b / 1024.0);
    return text;
}

// Throws OutOfMemory "<what> needs about N of memory; M available" when `bytes` is more than
// availableMemory() leaves. `what` says what was asked (a field of P plants of S segments).
inline void requireMemory(uint64_t bytes, const std::string& what) {
    const uint64_t available = availableMemory();
    if (bytes <= available) return;
    throw OutOfMemory(what + " needs about " + formatBytes(bytes) + " of memory; " + formatBytes(available) +
                      " available");
}

}  // namespace frond
