cmake_minimum_required(VERSION 3.25)

# ccache when present: a warm rebuild of the deal.II parts takes seconds, not minutes.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

project(cemdem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# lld links against deal.II's ~200 shared libraries in about a second (ld.bfd: ~40 s).
find_program(LLD_PROGRAM ld.lld)
if(LLD_PROGRAM)
  add_link_options(-fuse-ld=lld)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)

# deal.II as one interface target, release library only, headers as SYSTEM so
# that its warnings stay out of ours. Only fem_membrane/, the FE half of
# coupling/ and the parameter front end of apps/ link it.
include(${DEAL_II_TARGET_CONFIG})
add_library(cemdem_dealii INTERFACE)
target_include_directories(cemdem_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(cemdem_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS}
                                                   ${DEAL_II_USER_DEFINITIONS_RELEASE})
target_link_libraries(cemdem_dealii INTERFACE ${DEAL_II_LIBRARIES_RELEASE})

# Warnings for our own code.
add_library(cemdem_warnings INTERFACE)
# -Wno-psabi: GCC notes at every function taking a 32- or 64-byte vector
# that such vectors are passed differently with and without AVX. The kernels'
# lane vectors (dem/hertz_mindlin_law.cc, fem_membrane/gauss_points.h) never
# cross an interface another translation unit sees, so the note says nothing
# here; and GCC 12 emits it past a diagnostic pragma.
target_compile_options(cemdem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                 -Wnon-virtual-dtor -Woverloaded-virtual -Wno-psabi)

add_subdirectory(dem)
add_subdirectory(fem_membrane)
add_subdirectory(coupling)
add_subdirectory(snapshot)
add_subdirectory(triaxial)
add_subdirectory(analysis)
add_subdirectory(gap)
add_subdirectory(bench)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
