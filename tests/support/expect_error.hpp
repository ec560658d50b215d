#pragma once
// The message of the InputError that f() must throw (the test fails if it throws none).
#include "ricochet/errors.hpp"

#include <boost/test/unit_test.hpp>
#include <string>

namespace ricochet::test {

template <class F>
std::string inputErrorOf(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    BOOST_FAIL("expected an InputError");
    return {};
}

inline bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

}  // namespace ricochet::test
