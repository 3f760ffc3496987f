# libdjir: the DJI R SDK CAN protocol in C99. See README.md.
cmake_minimum_required(VERSION 3.13)
project(djir VERSION 0.1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(DJIR_CRC_SMALL_TABLES "16-entry CRC tables (96 B instead of 1.5 KiB of const data; default on Cortex-M0/M0+/M23)" OFF)
option(DJIR_CRC_FAST "Force the slicing-by-4/2 CRC tables on (3.5 KiB more const data; already the default where pointers are 64-bit, -DDJIR_CRC_FAST=0 in CFLAGS turns them off)" OFF)
option(DJIR_BUILD_TOOLS "Build the djir-decode conformance driver" ON)
option(DJIR_BUILD_TESTS "Build the unit and vector tests" ON)
option(DJIR_BUILD_EXAMPLES "Build the SocketCAN and slcan examples" ON)
option(DJIR_WERROR "Treat warnings as errors" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_C_FLAGS_RELEASE "-O2")

set(DJIR_WARNINGS)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(DJIR_WARNINGS -Wall -Wextra -pedantic -Wconversion -Wsign-conversion -Wshadow -Wcast-align)
  if(DJIR_WERROR)
    list(APPEND DJIR_WARNINGS -Werror)
  endif()
endif()

set(DJIR_SOURCES
  src/djir_common.c
  src/djir_crc.c
  src/djir_packet.c
  src/djir_stream.c
  src/djir_can.c
  src/djir_commands.c
  src/djir_message.c
  src/djir_client.c
  src/djir_motion.c)
set(DJIR_HEADERS
  include/djir.h
  include/djir_common.h
  include/djir_crc.h
  include/djir_packet.h
  include/djir_stream.h
  include/djir_can.h
  include/djir_commands.h
  include/djir_message.h
  include/djir_client.h
  include/djir_motion.h)

add_library(djir STATIC ${DJIR_SOURCES})
add_library(djir::djir ALIAS djir)
target_include_directories(djir PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/djir>)
target_compile_options(djir PRIVATE ${DJIR_WARNINGS})
if(DJIR_CRC_SMALL_TABLES)
  target_compile_definitions(djir PRIVATE DJIR_CRC_SMALL_TABLES=1)
endif()
if(DJIR_CRC_FAST)
  target_compile_definitions(djir PRIVATE DJIR_CRC_FAST=1)
endif()
set_target_properties(djir PROPERTIES PUBLIC_HEADER "${DJIR_HEADERS}")

install(TARGETS djir EXPORT djirTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/djir)
install(EXPORT djirTargets NAMESPACE djir:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/djir)
configure_package_config_file(cmake/djirConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/djirConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/djir)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/djirConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/djirConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/djirConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/djir)
# Relocatable: the prefix is found from the .pc file's own location (cmake --install --prefix).
file(RELATIVE_PATH DJIR_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/djir.pc.in ${CMAKE_CURRENT_BINARY_DIR}/djir.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/djir.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Host-only decode driver (tools/): the conformance twin of `djir decode`.
if(DJIR_BUILD_TOOLS OR DJIR_BUILD_TESTS)
  add_library(djir_decode_driver STATIC tools/decode_driver.c)
  target_include_directories(djir_decode_driver PUBLIC tools)
  target_link_libraries(djir_decode_driver PUBLIC djir)
  target_compile_options(djir_decode_driver PRIVATE ${DJIR_WARNINGS})
endif()
if(DJIR_BUILD_TOOLS)
  add_executable(djir-decode tools/djir_decode.c)
  target_link_libraries(djir-decode PRIVATE djir_decode_driver)
  target_compile_options(djir-decode PRIVATE ${DJIR_WARNINGS})
  set_target_properties(djir-decode PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  install(TARGETS djir-decode RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(DJIR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(DJIR_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
