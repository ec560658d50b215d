# ricochet_add_plugin(<name> <source>...)
#
# Builds a plugin library lib<name>.so that `ricochet ... --load-plugin lib<name>.so` loads: a MODULE
# library (loaded at run time, never linked against) compiled as C++20 against Ricochet::core, with the
# same floating-point flags as the core (no -ffast-math: results must be reproducible).
function(ricochet_add_plugin name)
  if(ARGC LESS 2)
    message(FATAL_ERROR "ricochet_add_plugin(${name}): give at least one source file")
  endif()
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE Ricochet::core)
  target_compile_features(${name} PRIVATE cxx_std_20)
  set_target_properties(${name} PROPERTIES CXX_EXTENSIONS OFF PREFIX "lib")
endfunction()
