// Errors as values at render's boundary (render may not include physics/expected.hpp): a value or
// one user-facing line naming what failed; the engine turns it into an exit code.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace hysim::render {

//! What went wrong, in one line (e.g. "no OpenGL context: X11: The DISPLAY environment variable is missing").
struct RenderError {
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::in_place_index<0>, std::move(value)) {}            // NOLINT: implicit by design
  Result(RenderError error) : data_(std::in_place_index<1>, std::move(error)) {}  // NOLINT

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
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const RenderError& error() const {
    assert(!has_value());
    return std::get<1>(data_);
  }

 private:
  std::variant<T, RenderError> data_;
};

//! Success, or the error that stopped the operation.
class [[nodiscard]] RenderStatus {
 public:
  RenderStatus() = default;
  RenderStatus(RenderError error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design
  bool has_value() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const RenderError& error() const {
    assert(!ok_);
    return error_;
  }

 private:
  RenderError error_{};
  bool ok_ = true;
};

}  // namespace hysim::render
