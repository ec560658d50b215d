#define BOOST_TEST_MODULE ricochet_physics
#include <boost/test/unit_test.hpp>
