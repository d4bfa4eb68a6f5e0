# Finds the project's Debian packages. Each miss stops configuration with the Debian package to
# install, so a fresh machine knows exactly what to apt-get (scripts/setup does it for you).

function(mocap_missing what debian_package)
    message(FATAL_ERROR
        "mocap-render: ${what} not found. Install it with:\n"
        "    sudo apt-get install ${debian_package}\n"
        "(or run scripts/setup, which installs every package the project needs).")
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
    mocap_missing("Eigen3" "libeigen3-dev")
endif()

find_package(fmt QUIET)
if(NOT TARGET fmt::fmt)
    mocap_missing("fmt" "libfmt-dev")
endif()

find_package(CLI11 QUIET)
if(NOT TARGET CLI11::CLI11)
    mocap_missing("CLI11" "libcli11-dev")
endif()

if(MOCAP_BUILD_TESTS)
    find_package(GTest QUIET)
    if(NOT TARGET GTest::gtest_main)
        mocap_missing("GoogleTest" "libgtest-dev")
    endif()
endif()

if(MOCAP_BUILD_BENCHMARKS)
    find_package(benchmark QUIET)
    if(NOT TARGET benchmark::benchmark)
        mocap_missing("Google Benchmark" "libbenchmark-dev")
    endif()
endif()
