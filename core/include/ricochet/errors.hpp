#pragma once
#include <stdexcept>
#include <string>

namespace ricochet {

/// Bad input from the user: a file, an element or a value at fault. The message names them.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A simulation that cannot go on (e.g. inelastic collapse): the state is still consistent and can be saved.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace ricochet
