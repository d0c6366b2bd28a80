// A small deterministic random number generator (PCG32, O'Neill 2014, "XSH RR" output) for the
// procedural plant and the randomised wind. Written out here rather than using <random>'s
// distributions, whose results are implementation-defined: the same seed must give the same plant
// and the same wind on every compiler and standard library.
#pragma once

#include <cstdint>

namespace frond {

struct Rng {
    uint64_t state = 0;
    uint64_t increment = 1;  // always odd; selects one of 2^63 independent streams

    // seed picks the position in the sequence, stream picks the sequence itself, so two
    // generators with the same seed and different streams are uncorrelated.
    explicit Rng(uint64_t seed = 0, uint64_t stream = 0x14057b7ef767814fULL)
        : increment((stream << 1u) | 1u) {
        nextU32();
        state += seed;
        nextU32();
    }

    // Uniform over all 2^32 values.
    uint32_t nextU32() {
        uint64_t old = state;
        state = old * 6364136223846793005ULL + increment;
        auto xorShifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        auto rotation = static_cast<uint32_t>(old >> 59u);
        return (xorShifted >> rotation) | (xorShifted << ((32u - rotation) & 31u));
    }

    // Uniform in [0, 1). Uses the top 24 bits, which a float represents exactly, so the result
    // never rounds up to 1.
    float nextFloat() { return static_cast<float>(nextU32() >> 8u) * (1.0f / 16777216.0f); }

    // Uniform in [lo, hi) for lo < hi (float rounding can rarely give hi itself); lo when lo == hi.
    float uniform(float lo, float hi) { return lo + (hi - lo) * nextFloat(); }
};

}  // namespace frond
