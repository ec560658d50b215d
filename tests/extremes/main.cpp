#define BOOST_TEST_MODULE ricochet_extremes
#include <boost/test/unit_test.hpp>
