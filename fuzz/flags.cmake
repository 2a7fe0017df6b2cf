# Included by the top-level CMakeLists.txt when TUBULE_FUZZ is ON, after the packages are found and
# before src/ is added: every target of this build directory (the libraries the fuzzers link) is
# compiled with coverage instrumentation for libFuzzer and with ASan + UBSan. Only the fuzz targets
# (fuzz/CMakeLists.txt) should be built in such a directory; see fuzz/README.md.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TUBULE_FUZZ=ON needs clang (libFuzzer is part of clang), but the C++ compiler is "
                      "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build directory with "
                      "CXX=clang++, e.g.: CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DTUBULE_FUZZ=ON")
endif()

# No -Werror here even when TUBULE_WERROR is on (CI): the project's warning flags are chosen for gcc
# (clang 14 does not know -Wshadow=local and warns about it on every file) and clang warns about things
# gcc does not; the fuzz build is there to find bugs, and gcc's -Werror build in `make test` keeps the
# warnings out. A normal variable hides the cache option for this directory only.
if(TUBULE_WERROR)
  message(STATUS "TUBULE_FUZZ: warnings are not errors in this build directory (see fuzz/flags.cmake)")
endif()
set(TUBULE_WERROR OFF)

# -fsanitize=fuzzer-no-link: coverage instrumentation without libFuzzer's main (the harnesses add
# -fsanitize=fuzzer). UBSan aborts on the first finding so that libFuzzer records it.
# -Wno-unknown-warning-option: cmake/warnings.cmake passes gcc's -Wshadow=local, unknown to clang 14.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -gline-tables-only -Wno-unknown-warning-option)
add_link_options(-fsanitize=address,undefined)

# toml++ is packaged as a shared library built with gcc: uninstrumented, so libFuzzer would see none of
# its parser. Here it is used header-only (the same version, 3.3), compiled into scene_io.cpp with the
# instrumentation; the shared library stays on the link line but supplies nothing.
if(TARGET tomlplusplus::tomlplusplus)
  set_property(TARGET tomlplusplus::tomlplusplus PROPERTY INTERFACE_COMPILE_OPTIONS -DTOML_HEADER_ONLY=1)
endif()
