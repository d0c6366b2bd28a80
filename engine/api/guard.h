// The API's edge: every entry point of frond::motion and frond::renderer runs its body through
// guarded(), so that what the engine throws (OutOfMemory, SystemFailure, bad_alloc;
// engine/base/result.h's convention) comes back as an Error and nothing crosses into the host.
#pragma once

#include <exception>
#include <new>
#include <string>

#include "engine/base/failure.h"
#include "engine/base/memory.h"
#include "frond/frond.hpp"

namespace frond::api {

// The Error of an exception thrown below the API.
inline Error caught(std::exception_ptr thrown) {
    try {
        std::rethrow_exception(thrown);
    } catch (const OutOfMemory& e) {
        return Error{ErrorCode::OutOfMemory, e.what()};
    } catch (const std::bad_alloc&) {
        return Error{ErrorCode::OutOfMemory, "out of memory"};
    } catch (const SystemFailure& e) {
        return Error{ErrorCode::System, e.what()};
    } catch (const std::exception& e) {
        return Error{ErrorCode::Internal, std::string("internal error: ") + e.what()};
    } catch (...) {
        return Error{ErrorCode::Internal, "internal error: an unknown exception"};
    }
}

// Runs `body`, turning anything it throws into an Error of the Expected it returns.
template <class F>
inline auto guarded(F&& body) -> decltype(body()) {
    try {
        return body();
    } catch (...) {
        return caught(std::current_exception());
    }
}

}  // namespace frond::api
