#pragma once
/// @file The one error hierarchy of flexgrip (docs/exit-codes.md).
///
/// Every library throws these; the command line maps them to exit codes in one place
/// (app/main.cpp through `exit_code`). Each class also derives from the standard exception a
/// C++ caller would expect (bad input is a std::invalid_argument, the others std::runtime_error),
/// and all of them from `flexgrip::Error`, which carries the kind:
///
///   kind             class            exit code
///   bad_input        InputError       3   a study, dataset or option value that is not valid
///   no_convergence   NoConvergence    4   a solver stopped before converging (says how far it got)
///   infeasible       Infeasible       5   no admissible input exists (the control law)
///   io               IoError          6   a file could not be read or written
///
/// Expected numerical outcomes inside a library (a Newton cut back, a contact lost) remain
/// returned statuses; these exceptions are for a caller that cannot go on.

#include <cstdio>
#include <stdexcept>
#include <string>

namespace flexgrip {

/// `text` on one line: newlines, tabs and other control characters (which a quoted fragment of
/// bad input can carry) written as \n, \t, \xNN. Every error flexgrip prints goes through it.
[[nodiscard]] inline std::string one_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\r')
      out += "\\r";
    else if (u < 0x20 || u == 0x7f)
      out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    else
      out += c;
  }
  return out;
}

enum class ErrorKind { bad_input, no_convergence, infeasible, io };

/// The kind of every flexgrip error; catch `const flexgrip::Error&` to handle them all.
class Error {
 public:
  virtual ~Error() = default;
  [[nodiscard]] virtual ErrorKind kind() const noexcept = 0;
  /// The message (the same text as std::exception::what of the concrete class).
  [[nodiscard]] virtual const char* message() const noexcept = 0;
};

/// Input that cannot be used. The message names the field, the value and what would be valid.
class InputError : public std::invalid_argument, public Error {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message), detail_(message) {}
  /// "FIELD: VALUE is not valid; VALID".
  InputError(const std::string& field, const std::string& value, const std::string& valid)
      : std::invalid_argument(field + ": " + value + " is not valid; " + valid),
        field_(field),
        detail_(value + " is not valid; " + valid) {}
  /// "FIELD: DETAIL", its two parts kept: a reader that knows the field better (a file's line, a
  /// table's key) says the detail under its own name.
  [[nodiscard]] static InputError about(const std::string& field, const std::string& detail) { return {field, detail, Parts{}}; }
  [[nodiscard]] ErrorKind kind() const noexcept override { return ErrorKind::bad_input; }
  [[nodiscard]] const char* message() const noexcept override { return what(); }
  /// The field the message names (empty for a message given whole).
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  /// The message without "FIELD: " (the whole message when it was given whole).
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }

 private:
  struct Parts {};
  InputError(const std::string& field, const std::string& detail, Parts)
      : std::invalid_argument(field + ": " + detail), field_(field), detail_(detail) {}
  std::string field_, detail_;
};

/// A solver stopped before converging; the message says how far it got.
class NoConvergence : public std::runtime_error, public Error {
 public:
  explicit NoConvergence(const std::string& message) : std::runtime_error(message) {}
  [[nodiscard]] ErrorKind kind() const noexcept override { return ErrorKind::no_convergence; }
  [[nodiscard]] const char* message() const noexcept override { return what(); }
};

/// No admissible input exists (the control law found none).
class Infeasible : public std::runtime_error, public Error {
 public:
  explicit Infeasible(const std::string& message) : std::runtime_error(message) {}
  [[nodiscard]] ErrorKind kind() const noexcept override { return ErrorKind::infeasible; }
  [[nodiscard]] const char* message() const noexcept override { return what(); }
};

/// A file could not be read or written.
class IoError : public std::runtime_error, public Error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
  [[nodiscard]] ErrorKind kind() const noexcept override { return ErrorKind::io; }
  [[nodiscard]] const char* message() const noexcept override { return what(); }
};

/// The same error with `prefix` in front of its message, thrown with its kind kept: for a caller
/// that adds where the error happened (a stage, a file). Call inside a catch block.
[[noreturn]] inline void rethrow_with_prefix(const std::string& prefix) {
  try {
    throw;
  } catch (const InputError& e) {
    throw InputError(prefix + e.what());
  } catch (const NoConvergence& e) {
    throw NoConvergence(prefix + e.what());
  } catch (const Infeasible& e) {
    throw Infeasible(prefix + e.what());
  } catch (const IoError& e) {
    throw IoError(prefix + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(prefix + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(prefix + e.what());
  }
}

/// A number as a person would write it in a message: "%g" (6 significant digits).
[[nodiscard]] inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace flexgrip
