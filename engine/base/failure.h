// The one exception the engine throws for a failure of the machine under it: a Vulkan call that
// returned an error no caller can act on (a lost device, a driver that refused), never for
// input a user can fix (that is an Error value, engine/base/result.h) and never for memory
// (OutOfMemory, engine/base/memory.h, a std::bad_alloc). The edges catch it and print what()
// as one line: tools/frond/main.cpp (exit 1), engine/api (an ErrorCode::System).
#pragma once

#include <stdexcept>
#include <string>

namespace frond {

class SystemFailure : public std::runtime_error {
public:
    explicit SystemFailure(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace frond
