#pragma once
// \brief A small std::expected-like result type: components return errors, they do not throw
// across their boundaries (CONVENTIONS.md) and they do not log; the caller logs once.

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace sov {

/// \brief Kinds of failure a caller may react to differently.
enum class ErrorCode {
  kInvalidInput,  ///< malformed data from a file, a peer or a user
  kNotFound,      ///< a named file or device is missing
  kIo,            ///< reading or writing failed
  kTimeout,       ///< a deadline passed
  kUnsupported,   ///< a valid request this build or device cannot serve
  kInternal,      ///< a programming error surfaced as a value
};

/// \brief An error with a human-readable message that names the file and line where there is one.
struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;
};

inline Error make_error(ErrorCode code, std::string message) {
  return Error{code, std::move(message)};
}

/// \brief Either a value or an Error.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    assert(ok());
    return std::get<0>(v_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(v_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(v_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    assert(!ok());
    return std::get<1>(v_);
  }

 private:
  std::variant<T, Error> v_;
};

/// \brief Result of an operation that yields no value.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const {
    assert(!ok_);
    return error_;
  }

 private:
  Error error_;
  bool ok_ = true;
};

using Status = Result<void>;

}  // namespace sov
