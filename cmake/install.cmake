# `cmake --install <build> --prefix P`: the ricochet program, the core library, the plugin API headers and a
# CMake package, so that a plugin built elsewhere can do find_package(Ricochet REQUIRED).
include(CMakePackageConfigHelpers)

# The installed program finds the core library beside it (<prefix>/lib), wherever the prefix is.
set_target_properties(ricochet PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ricochet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(RICOCHET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Ricochet)
file(STRINGS ${PROJECT_SOURCE_DIR}/core/include/ricochet/plugin_abi.hpp abi_line
     REGEX "^#define RICOCHET_PLUGIN_ABI_VERSION [0-9]+")
string(REGEX REPLACE ".* ([0-9]+)$" "\\1" RICOCHET_PLUGIN_ABI_VERSION "${abi_line}")
install(EXPORT RicochetTargets NAMESPACE Ricochet:: DESTINATION ${RICOCHET_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/RicochetConfig.cmake.in
  ${PROJECT_BINARY_DIR}/RicochetConfig.cmake INSTALL_DESTINATION ${RICOCHET_CMAKE_DIR})
# Plugins are compiled against one exact plugin ABI, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/RicochetConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/RicochetConfig.cmake ${PROJECT_BINARY_DIR}/RicochetConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/RicochetPlugin.cmake DESTINATION ${RICOCHET_CMAKE_DIR})
