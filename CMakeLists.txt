cmake_minimum_required(VERSION 3.25)
project(tubule VERSION 0.1.0 LANGUAGES CXX)

# tubule: multi-scale procedural animation of microtubule dynamics (Klein et al., IEEE TVCG 2020).
# One library target per layer; layers point one way (see docs/architecture.md):
#   core <- anim <- {fiber, lattice, dynamics} <- cap <- scene/model <- {render, export} <- apps

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(TUBULE_WERROR "Treat warnings as errors (on in CI)" OFF)
option(TUBULE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TUBULE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TUBULE_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(TUBULE_FUZZ "Build the libFuzzer targets (clang only; instruments the whole build dir, see fuzz/README.md)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/warnings.cmake)

find_package(glm CONFIG REQUIRED)
find_package(tomlplusplus 3 CONFIG REQUIRED)
find_package(CLI11 2 CONFIG REQUIRED)
find_package(fmt 9 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
# molecule and render layers: PDB/mmCIF through header-only gemmi, Embree ray tracing, PNG frames
find_package(embree 3.13 CONFIG REQUIRED)  # target `embree`
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(pegtl CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_path(GEMMI_INCLUDE_DIR gemmi/mmread.hpp REQUIRED)
find_package(TIFF REQUIRED)
# viewer (`tubule view`): GLFW window, Dear ImGui 1.86 (static, GLFW and OpenGL3 backends inside), epoxy for GL
find_package(glfw3 3.3 CONFIG REQUIRED)  # target `glfw`
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

if(TUBULE_FUZZ)
  include(fuzz/flags.cmake)
endif()
add_subdirectory(src)
add_subdirectory(apps)
if(TUBULE_FUZZ)
  add_subdirectory(fuzz)
endif()

if(TUBULE_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
if(TUBULE_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
