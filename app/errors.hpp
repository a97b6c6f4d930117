#pragma once
/// @file Exit codes of `flexgrip` and the app's own error types (docs/exit-codes.md).

#include "errors/errors.hpp"

#include <initializer_list>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace flexgrip::app {

/// Documented process exit codes.
enum class ExitCode : int {
  ok = 0,
  internal = 1,        ///< a bug: an unexpected exception
  usage = 2,           ///< bad command line (unknown option, missing argument)
  bad_input = 3,       ///< a study, dataset or option value that is not valid
  no_convergence = 4,  ///< a solver stopped before converging (reported, nothing written)
  infeasible = 5,      ///< the control law found no admissible input (result still printed)
  io = 6,              ///< a file could not be read or written
  out_of_memory = 7,   ///< an allocation failed (the problem does not fit the machine)
};

using flexgrip::one_line;

using flexgrip::InputError;
using flexgrip::IoError;
using flexgrip::NoConvergence;

/// The machine could not hold the problem (a std::bad_alloc, with the stage it happened in):
/// not a bug and not bad input, since the same study may run on a larger machine.
class OutOfMemory : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `call()`, with an InputError about one of the library's parameters named as the command
/// line's option that sets it: each of `names` is {parameter, option} ({"hinge", "--hinge"}). The
/// library names its own parameters, the command line its flags; any other error (a study key's)
/// passes as it is.
template <class Call>
auto with_option_names(Call&& call, std::initializer_list<std::pair<const char*, const char*>> names) {
  try {
    return call();
  } catch (const InputError& e) {
    for (const auto& [parameter, option] : names)
      if (e.field() == parameter) throw InputError::about(option, e.detail());
    throw;
  }
}

/// The exit code of an error (docs/exit-codes.md): the one place where the error hierarchy of
/// errors/errors.hpp meets the process's exit status. Bad input that a third-party parser
/// reports as std::invalid_argument is bad input too, a failed allocation is out of memory;
/// anything else is a bug.
[[nodiscard]] inline ExitCode exit_code(const std::exception& e) {
  if (const auto* f = dynamic_cast<const flexgrip::Error*>(&e)) {
    switch (f->kind()) {
      case flexgrip::ErrorKind::bad_input:
        return ExitCode::bad_input;
      case flexgrip::ErrorKind::no_convergence:
        return ExitCode::no_convergence;
      case flexgrip::ErrorKind::infeasible:
        return ExitCode::infeasible;
      case flexgrip::ErrorKind::io:
        return ExitCode::io;
    }
  }
  if (dynamic_cast<const std::bad_alloc*>(&e) || dynamic_cast<const OutOfMemory*>(&e)) return ExitCode::out_of_memory;
  if (dynamic_cast<const std::invalid_argument*>(&e)) return ExitCode::bad_input;
  return ExitCode::internal;
}

}  // namespace flexgrip::app
