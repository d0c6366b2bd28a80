// A value or the reason there is none. Errors that users can cause (files, flags, devices) are
// carried as values to the edge of the program, which prints them; the engine never exits.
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
