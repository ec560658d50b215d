add_executable(ricochet
  ricochet/main.cpp
  ricochet/cmd_init.cpp
  ricochet/cmd_run.cpp
  ricochet/cmd_info.cpp
  ricochet/cmd_plugins.cpp
  ricochet/cmd_edit.cpp
  ricochet/cmd_check.cpp
  ricochet/cmd_plot.cpp
  ricochet/generate.cpp
  ricochet/generate_dsmc.cpp)
target_link_libraries(ricochet PRIVATE ricochet_plugins ricochet_core Boost::program_options)
target_include_directories(ricochet PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ricochet)
target_compile_definitions(ricochet PRIVATE RICOCHET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
