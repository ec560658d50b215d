# The engine: knows plugin *kinds*, never a concrete plugin.
add_library(ricochet_core STATIC
  src/params.cpp
  src/results.cpp
  src/state_file.cpp
  src/system.cpp
  src/scheduler.cpp
  src/event_queue.cpp
  src/block_average.cpp
  src/text_util.cpp
  src/diagnostics.cpp)
target_include_directories(ricochet_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(ricochet_core PUBLIC Eigen3::Eigen Boost::boost ZLIB::ZLIB)
set_target_properties(ricochet_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
