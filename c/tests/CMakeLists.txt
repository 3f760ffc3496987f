# C tests (tests/test_api.c, tests/test_client.c, tests/test_internal.c, tests/test_regressions.c,
# tests/test_vectors.c, tests/test_motion.c,
# run by ctest in `make -C c test`). Tier 1 (test_api, test_client): black-box, public headers only. Tier 2
# (test_internal): white-box invariants of the reassembler and table equivalence.
# test_vectors: every vectors/*.json file, compiled in by tools/gen_vectors_header.py.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(DJIR_VECTORS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../vectors CACHE PATH "vectors/ directory")
file(GLOB DJIR_VECTOR_FILES ${DJIR_VECTORS_DIR}/*.json)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/vectors_data.h
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/../tools/gen_vectors_header.py
          ${DJIR_VECTORS_DIR} ${CMAKE_CURRENT_BINARY_DIR}/vectors_data.h
  DEPENDS ${DJIR_VECTOR_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/../tools/gen_vectors_header.py
  COMMENT "Generating vectors_data.h from vectors/*.json")

set(DJIR_TEST_WARNINGS -Wall -Wextra -pedantic -Wshadow)
if(DJIR_WERROR)
  list(APPEND DJIR_TEST_WARNINGS -Werror)
endif()

add_executable(test_api test_api.c)
target_link_libraries(test_api PRIVATE djir)
add_executable(test_client test_client.c)
target_link_libraries(test_client PRIVATE djir)
add_executable(test_internal test_internal.c)
target_link_libraries(test_internal PRIVATE djir)
# A second copy of the CRC code with the small tables, symbols renamed, to compare.
add_library(djir_crc_small OBJECT ../src/djir_crc.c)
target_include_directories(djir_crc_small PRIVATE ../include)
target_compile_definitions(djir_crc_small PRIVATE DJIR_CRC_SMALL_TABLES=1
  djir_crc16_update=small_crc16_update djir_crc32_update=small_crc32_update
  djir_crc16=small_crc16 djir_crc32=small_crc32 djir_crc16_header=small_crc16_header)
add_library(djir_crc_fast OBJECT ../src/djir_crc.c)
target_include_directories(djir_crc_fast PRIVATE ../include)
target_compile_definitions(djir_crc_fast PRIVATE DJIR_CRC_FAST=1
  djir_crc16_update=fast_crc16_update djir_crc32_update=fast_crc32_update
  djir_crc16=fast_crc16 djir_crc32=fast_crc32 djir_crc16_header=fast_crc16_header)
add_library(djir_crc_plain OBJECT ../src/djir_crc.c)
target_include_directories(djir_crc_plain PRIVATE ../include)
target_compile_definitions(djir_crc_plain PRIVATE DJIR_CRC_FAST=0
  djir_crc16_update=plain_crc16_update djir_crc32_update=plain_crc32_update
  djir_crc16=plain_crc16 djir_crc32=plain_crc32 djir_crc16_header=plain_crc16_header)
# The reassembler without its fast paths (what -Os builds get), to compare event by event.
add_library(djir_stream_lean OBJECT ../src/djir_stream.c)
target_include_directories(djir_stream_lean PRIVATE ../include)
target_compile_definitions(djir_stream_lean PRIVATE DJIR_STREAM_FAST_PATHS=0
  djir_stream_init=lean_stream_init djir_stream_feed=lean_stream_feed djir_stream_flush=lean_stream_flush
  djir_stream_reset=lean_stream_reset djir_stream_buffered=lean_stream_buffered)
target_sources(test_internal PRIVATE $<TARGET_OBJECTS:djir_crc_small> $<TARGET_OBJECTS:djir_crc_fast>
  $<TARGET_OBJECTS:djir_crc_plain> $<TARGET_OBJECTS:djir_stream_lean>)
# One test per fixed bug (see its header); it compiles ../src/djir_crc.c in itself, renamed.
add_executable(test_regressions test_regressions.c)
target_link_libraries(test_regressions PRIVATE djir)
add_executable(test_vectors test_vectors.c msg_pack.c ${CMAKE_CURRENT_BINARY_DIR}/vectors_data.h)
target_include_directories(test_vectors PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_vectors PRIVATE djir_decode_driver)

# test_motion: vectors/motion.json through djir_motion (tools/gen_motion_header.py).
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/motion_data.h
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/../tools/gen_motion_header.py
          ${DJIR_VECTORS_DIR} ${CMAKE_CURRENT_BINARY_DIR}/motion_data.h
  DEPENDS ${DJIR_VECTORS_DIR}/motion.json ${CMAKE_CURRENT_SOURCE_DIR}/../tools/gen_motion_header.py
  COMMENT "Generating motion_data.h from vectors/motion.json")
add_executable(test_motion test_motion.c ${CMAKE_CURRENT_BINARY_DIR}/motion_data.h)
target_include_directories(test_motion PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_motion PRIVATE djir)

foreach(t test_api test_client test_internal test_regressions test_vectors test_motion)
  target_compile_options(${t} PRIVATE ${DJIR_TEST_WARNINGS})
  add_test(NAME ${t} COMMAND ${t})
endforeach()
# Generated vector strings can exceed C99's 4095-character minimum (gcc and clang take them).
target_compile_options(test_vectors PRIVATE -Wno-overlength-strings)
