# Benchmarks (not run by ctest: they time things). `ricochet_bench --help` lists the options;
# bench/run_core.sh runs the standard cases.
add_executable(ricochet_bench ricochet_bench.cpp ${PROJECT_SOURCE_DIR}/apps/ricochet/generate.cpp)
target_link_libraries(ricochet_bench PRIVATE ricochet_plugins ricochet_core)
target_include_directories(ricochet_bench PRIVATE ${PROJECT_SOURCE_DIR}/apps/ricochet)
