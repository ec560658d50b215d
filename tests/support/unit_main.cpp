#define BOOST_TEST_MODULE ricochet_unit
#include <boost/test/unit_test.hpp>
