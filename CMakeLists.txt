cmake_minimum_required(VERSION 3.25)
project(mocap_render VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOCAP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MOCAP_BUILD_GL_TESTS "Build the OpenGL (OSMesa) tests and golden frames" ON)
option(MOCAP_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(MOCAP_WERROR "Treat compiler warnings as errors" OFF)
option(MOCAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOCAP_BUILD_FUZZERS "Build the libFuzzer targets (clang; implies MOCAP_SANITIZE)" OFF)
if(MOCAP_BUILD_FUZZERS)
    set(MOCAP_SANITIZE ON)
    # Every library gets coverage instrumentation for the fuzzer.
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

message(STATUS "mocap-render options: MOCAP_BUILD_TESTS=${MOCAP_BUILD_TESTS} "
               "MOCAP_BUILD_BENCHMARKS=${MOCAP_BUILD_BENCHMARKS} MOCAP_WERROR=${MOCAP_WERROR} "
               "MOCAP_SANITIZE=${MOCAP_SANITIZE} MOCAP_BUILD_FUZZERS=${MOCAP_BUILD_FUZZERS}")

include(cmake/MocapDependencies.cmake)

# JSON output (`joints --format json`) goes through nlohmann::json (header-only). Reported like
# the packages in cmake/MocapDependencies.cmake: a miss names the Debian package to install.
find_package(nlohmann_json 3 QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
    mocap_missing("nlohmann::json (JSON for Modern C++) 3.x" "nlohmann-json3-dev")
endif()

# Warnings and sanitizers travel through one INTERFACE target that every module links.
# No -march=native: golden outputs must reproduce on any x86-64 machine.
add_library(mocap_warnings INTERFACE)
target_compile_options(mocap_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(MOCAP_WERROR)
    target_compile_options(mocap_warnings INTERFACE -Werror)
endif()
if(MOCAP_SANITIZE)
    target_compile_options(mocap_warnings INTERFACE -fsanitize=address,undefined
                                                    -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(mocap_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(src)

if(MOCAP_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(MOCAP_BUILD_BENCHMARKS)
    add_subdirectory(bench)
endif()
if(MOCAP_BUILD_FUZZERS)
    add_subdirectory(tests/fuzz)
endif()
