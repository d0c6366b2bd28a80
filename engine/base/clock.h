// Wall time for the figures frond prints and measures (steady_clock, milliseconds).
#pragma once

#include <chrono>

namespace frond {

inline double millisecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace frond
