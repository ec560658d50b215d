#pragma once
#include <stdexcept>
#include <string>

namespace ricochet {

/// Bad input from the user: a file, an element or a value at fault. The message names them.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A mistake on the command line found only when a value is used (e.g. an unknown plugin type in --add-output):
/// exit status 2, as for a bad option, but handled wherever bad input is.
class UsageError : public InputError {
public:
    using InputError::InputError;
};

/// A simulation that cannot go on (e.g. inelastic collapse): the state is still consistent and can be saved.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// An output that could not be written (a full disk, a failed rename): the work was done but not kept, so the
/// command failed (exit status 1), whatever file it was.
class WriteError : public RunError {
public:
    using RunError::RunError;
};

}  // namespace ricochet
