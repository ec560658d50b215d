# An output plugin built outside Ricochet, against an installed copy:
#   cmake -B build -DCMAKE_PREFIX_PATH=<where Ricochet is installed> && cmake --build build
#   ricochet run start.xml.gz --collisions 100000 --load-plugin build/libpair_separation.so \
#       --add-output PairSeparation:bins=50
cmake_minimum_required(VERSION 3.20)
project(pair_separation LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Ricochet REQUIRED)
ricochet_add_plugin(pair_separation pair_separation.cpp)
