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

find_package(tomlplusplus QUIET)
if(NOT TARGET tomlplusplus::tomlplusplus)
    mocap_missing("toml++" "libtomlplusplus-dev")
endif()

find_package(CLI11 QUIET)
if(NOT TARGET CLI11::CLI11)
    mocap_missing("CLI11" "libcli11-dev")
endif()

find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
    mocap_missing("pkg-config" "pkg-config")
endif()
pkg_check_modules(OSMesa QUIET IMPORTED_TARGET osmesa)
if(NOT OSMesa_FOUND)
    mocap_missing("OSMesa (Mesa's offscreen OpenGL)" "libosmesa6-dev")
endif()
pkg_check_modules(EGL QUIET IMPORTED_TARGET egl)
if(NOT EGL_FOUND)
    mocap_missing("EGL" "libegl-dev")
endif()
if(NOT EXISTS /usr/include/GL/glcorearb.h)
    mocap_missing("OpenGL core headers (GL/glcorearb.h)" "libgl-dev")
endif()

# pkg-config rather than Debian 12's OpenImageIOConfig.cmake, whose imported target names
# /usr/include/opencv4 and Imath's Python bindings, which are not installed with it.
pkg_check_modules(OpenImageIO QUIET IMPORTED_TARGET OpenImageIO)
if(NOT OpenImageIO_FOUND)
    mocap_missing("OpenImageIO" "libopenimageio-dev")
endif()

# FFmpeg's libraries, linked in process for video output (never an ffmpeg subprocess).
pkg_check_modules(FFmpeg QUIET IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
if(NOT FFmpeg_FOUND)
    mocap_missing("FFmpeg libraries (libavformat, libavcodec, libavutil, libswscale)"
                  "libavformat-dev libavcodec-dev libavutil-dev libswscale-dev")
endif()

# libavfilter's ssim and psnr filters score compared frames; loaded only by `compare` and `golden`
# (compare/metrics_backend.h), as its dependency tree is large.
pkg_check_modules(AVFilter QUIET IMPORTED_TARGET libavfilter)
if(NOT AVFilter_FOUND)
    mocap_missing("FFmpeg's libavfilter" "libavfilter-dev")
endif()

# pugixml writes the JUnit reports of `compare` and `golden`.
find_package(pugixml QUIET)
if(NOT TARGET pugixml::pugixml)
    mocap_missing("pugixml" "libpugixml-dev")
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
