// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Expected<T>: either a T or a core::Error, shaped like C++23 std::expected<T, Error> so it can be
// swapped for it later. Accessing the wrong alternative is a programmer error and aborts (CHECK).
#pragma once

#include <utility>
#include <variant>

#include "core/check.h"
#include "core/error.h"

namespace mocap::core {

// Wraps an Error so that `return Unexpected(err);` reads like std::unexpected.
struct Unexpected {
    explicit Unexpected(Error e) : error(std::move(e)) {}
    Error error;
};

template <typename T>
class [[nodiscard]] Expected {
  public:
    Expected(T value) : storage_(std::in_place_index<0>, std::move(value)) {}
    Expected(Unexpected u) : storage_(std::in_place_index<1>, std::move(u.error)) {}
    Expected(Error e) : storage_(std::in_place_index<1>, std::move(e)) {}

    bool has_value() const { return storage_.index() == 0; }
    explicit operator bool() const { return has_value(); }

    T& value() & {
        CHECK(has_value());
        return std::get<0>(storage_);
    }
    const T& value() const& {
        CHECK(has_value());
        return std::get<0>(storage_);
    }
    T&& value() && {
        CHECK(has_value());
        return std::get<0>(std::move(storage_));
    }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T&& operator*() && { return std::move(*this).value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const Error& error() const& {
        CHECK(!has_value());
        return std::get<1>(storage_);
    }
    Error&& error() && {
        CHECK(!has_value());
        return std::get<1>(std::move(storage_));
    }

  private:
    std::variant<T, Error> storage_;
};

// Expected<void>: success or an Error.
template <>
class [[nodiscard]] Expected<void> {
  public:
    Expected() = default;
    Expected(Unexpected u) : error_(std::move(u.error)), has_error_(true) {}
    Expected(Error e) : error_(std::move(e)), has_error_(true) {}

    bool has_value() const { return !has_error_; }
    explicit operator bool() const { return has_value(); }
    const Error& error() const& {
        CHECK(has_error_);
        return error_;
    }
    Error&& error() && {
        CHECK(has_error_);
        return std::move(error_);
    }

  private:
    Error error_{ErrorKind::kInternal, ""};
    bool has_error_ = false;
};

}  // namespace mocap::core

// Error propagation, as absl's RETURN_IF_ERROR / ASSIGN_OR_RETURN. Both work in any function
// returning an Expected<U> (or an Error): the failure is returned as it is.
//
//   MOCAP_TRY(WriteHeader(file));                        // any Expected; a value is dropped
//   MOCAP_ASSIGN_OR_RETURN(auto clip, BuildClip(raw));   // declares, or assigns to an lvalue
//   MOCAP_ASSIGN_OR_RETURN(const Big& big, MakeBig());   // binds to the value in the hidden
//                                                         // result, which lives to the scope's end
// The expression may contain commas (it is the macro's last argument); the left side may not.
#define MOCAP_TRY(...)                                                    \
    do {                                                                  \
        if (auto mocap_try_result_ = (__VA_ARGS__); !mocap_try_result_) { \
            return std::move(mocap_try_result_).error();                  \
        }                                                                 \
    } while (false)

#define MOCAP_ASSIGN_OR_RETURN(lhs, ...) \
    MOCAP_ASSIGN_OR_RETURN_IMPL_(MOCAP_CONCAT_(mocap_assign_, __LINE__), lhs, __VA_ARGS__)
#define MOCAP_CONCAT_INNER_(a, b) a##b
#define MOCAP_CONCAT_(a, b) MOCAP_CONCAT_INNER_(a, b)
#define MOCAP_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, ...) \
    auto tmp = (__VA_ARGS__);                       \
    if (!tmp) return std::move(tmp).error();        \
    lhs = std::move(tmp).value()
