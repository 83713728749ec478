#pragma once
// Results at the library boundary: a value or one clear message. Nothing
// inside the engine throws past a function that returns one of these.
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace penumbra {

struct Error {
  std::string message;  // "file:line:col: what is wrong; what would be right"
};

template <class T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}
  Result(Error error) : state_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<T>(state_); }
  T&& value() && { return std::get<T>(std::move(state_)); }
  const T& value() const& { return std::get<T>(state_); }
  const Error& error() const { return std::get<Error>(state_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  std::variant<T, Error> state_;
};

/// A Result with no value: success, or one message.
class Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)) {}
  bool ok() const { return !error_; }
  explicit operator bool() const { return ok(); }
  const std::string& message() const { return error_->message; }
  /// The failure itself, so that a Result-returning caller passes it on as
  /// it is: `if (Status s = step(); !s) return s.error();`.
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};

}  // namespace penumbra
