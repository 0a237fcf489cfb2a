// Errors as values at module boundaries, one kind for every module: Expected<T> holds a T or an
// Error (std::expected-style, kept to C++20 so that clang 14, used for fuzzing, compiles it too).
// The error's kind decides what the caller does and the exit code; its message is one located line
// for the user and is never read by control flow. Standard library only, so every module, the
// leaves physics and render included, may use it.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace hysim::base {

//! What an error means for the caller: retry-or-fail decisions read this, never the message text.
enum class ErrorKind {
  bad_input,     //!< the input is invalid or impossible as given (exit 2)
  does_not_fit,  //!< a valid request that this place or draw cannot hold: another draw may (exit 2)
  device,        //!< a device is absent, lost or refuses I/O: the machine's state, not the input's (exit 1)
  internal,      //!< a failure of the program, not of the input (exit 1)
};

//! The process exit code of an error of this kind: 2 for the input's fault (bad input, does not
//! fit), 1 for a device's or the program's (a device asked for and not found exits 1 as it did).
constexpr int exit_code(ErrorKind kind) noexcept {
  return kind == ErrorKind::bad_input || kind == ErrorKind::does_not_fit ? 2 : 1;
}

constexpr const char* to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::bad_input:
      return "bad input";
    case ErrorKind::does_not_fit:
      return "does not fit";
    case ErrorKind::device:
      return "device";
    case ErrorKind::internal:
      return "internal";
  }
  return "internal";
}

//! A user-facing error: one line that names the input, the field and the allowed range, and its kind.
struct Error {
  std::string message;
  ErrorKind kind = ErrorKind::bad_input;
};

//! Makes an Error; `return fail("...")` converts to any Expected<T>.
inline Error fail(std::string message) { return Error{std::move(message), ErrorKind::bad_input}; }
inline Error fail(ErrorKind kind, std::string message) { return Error{std::move(message), kind}; }
//! The same error with context in front of its message, its kind kept.
inline Error prefixed(const std::string& context, Error error) { return Error{context + error.message, error.kind}; }

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::in_place_index<0>, std::move(value)) {}      // NOLINT: implicit by design
  Expected(Error error) : data_(std::in_place_index<1>, std::move(error)) {}  // NOLINT

  bool has_value() const noexcept { return data_.index() == 0; }
  explicit operator bool() const noexcept { return has_value(); }

  T& value() & {
    assert(has_value());
    return std::get<0>(data_);
  }
  const T& value() const& {
    assert(has_value());
    return std::get<0>(data_);
  }
  T&& value() && {
    assert(has_value());
    return std::get<0>(std::move(data_));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const& {
    assert(!has_value());
    return std::get<1>(data_);
  }

 private:
  std::variant<T, Error> data_;
};

//! Success or an Error, for operations that return nothing.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design
  static Status ok() { return Status(); }

  bool has_value() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const Error& error() const {
    assert(!ok_);
    return error_;
  }

 private:
  Error error_{};
  bool ok_ = true;
};

}  // namespace hysim::base

namespace hysim {
// The error idiom is spelled without a prefix in every module (`Expected<Mesh>`, `fail(...)`).
using base::Error;
using base::ErrorKind;
using base::exit_code;
using base::Expected;
using base::fail;
using base::prefixed;
using base::Status;
}  // namespace hysim
