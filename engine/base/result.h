// A value or the reason there is none: the engine's one error convention.
// - What a user or a caller can cause (a file, a flag, a JSON field, a device that does not
//   match, a count that does not fit the renderer) is a value: Result<T>, or Status for a step
//   that yields nothing. It is carried to the edge of the program, which prints its one line.
// - What the machine under us does (a failed Vulkan call, a lost device) is one exception type,
//   SystemFailure (engine/base/failure.h); memory running out is OutOfMemory
//   (engine/base/memory.h, a std::bad_alloc). Neither is caught inside the engine: the edges
//   (tools/frond/main.cpp, engine/api's entry points) catch both and print or return one line.
// The engine never aborts or exits; asserts state invariants of its own code, not of input.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace frond {

struct Error {
    std::string message;  // one line, naming the file, field and value where there is one
};

template <class T>
class Result {
public:
    Result(T value) : value_(std::move(value)) {}
    Result(Error error) : error_(std::move(error.message)) {}

    explicit operator bool() const { return value_.has_value(); }
    T& operator*() { return *value_; }
    const T& operator*() const { return *value_; }
    T* operator->() { return &*value_; }
    const T* operator->() const { return &*value_; }
    const std::string& error() const { return error_; }

private:
    std::optional<T> value_;
    std::string error_;
};

// A step that yields nothing but can fail. The one convention for "done or why not" across the
// engine: `Status s = f(); if (!s) return Error{s.error()};` (Result<bool> and std::optional<Error>
// were both used for this before; neither is).
template <>
class Result<void> {
public:
    Result() = default;
    Result(Error error) : failed_(true), error_(std::move(error.message)) {}

    explicit operator bool() const { return !failed_; }
    const std::string& error() const { return error_; }

private:
    bool failed_ = false;
    std::string error_;
};

using Status = Result<void>;

}  // namespace frond
