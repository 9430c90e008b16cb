cmake_minimum_required(VERSION 3.22)
project(vidx VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(VIDX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VIDX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VIDX_BUILD_BENCH "Build the benchmarks" ON)
option(VIDX_BUILD_DEV_TOOLS "Build the developer tools in tools/ (measurements behind docs, scene rendering)" OFF)
option(VIDX_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments everything with ASan and UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(VIDX_SANITIZE)
  # float-cast-overflow is not part of -fsanitize=undefined: it catches a
  # double out of int range cast to int (a hostile box or coordinate).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

if(VIDX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VIDX_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library; the fuzz_* mains link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow
                      -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(Threads REQUIRED)

# Where the real data lives (read-only, never committed); tests skip when absent.
set(VIDX_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder with pets09-s2l1, weizmann-subset, mocap-bandai")
get_filename_component(VIDX_SHARED_DATA_DIR "${VIDX_SHARED_DATA_DIR}" ABSOLUTE)

configure_file(core/version.h.in ${CMAKE_BINARY_DIR}/generated/core/version.h @ONLY)

# Every target sees the repository root, so includes read "tracker/blob_graph.h".
include_directories(${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)

if(VIDX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# vidx_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [LABELS x])
# One GoogleTest executable registered with CTest test by test.
function(vidx_add_test name)
  if(NOT VIDX_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${name} PRIVATE
    VIDX_SHARED_DATA_DIR="${VIDX_SHARED_DATA_DIR}"
    VIDX_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    VIDX_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Arrows point down: cli -> indexer -> {tracker, recognizer, db} -> core; cli -> {analytics, formats} -> core.
foreach(folder IN ITEMS core testing formats db tracker recognizer synth eval datasets models indexer analytics cli tests
                        fuzz)
  add_subdirectory(${folder})
endforeach()
if(VIDX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VIDX_BUILD_DEV_TOOLS)
  add_subdirectory(tools)
endif()
