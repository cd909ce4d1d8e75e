cmake_minimum_required(VERSION 3.20)
# Clang when it is installed and no compiler was asked for (CC/CXX, -DCMAKE_CXX_COMPILER): the
# same sources give the same bits with GCC and Clang (ctest same_bits), and Clang's step is
# 1.2-1.3x faster on the paper's cell (README, "Speed": GCC spills registers in the pair pass,
# and libgomp's barriers cost more than libomp's).
if(NOT DEFINED CMAKE_CXX_COMPILER AND NOT DEFINED ENV{CXX} AND NOT DEFINED ENV{CC})
  find_program(SHEARCELL_CLANGXX NAMES clang++ clang++-14)
  find_program(SHEARCELL_CLANG NAMES clang clang-14)
  file(GLOB SHEARCELL_LIBOMP /usr/lib/llvm-*/lib/libomp.so /usr/lib/x86_64-linux-gnu/libomp.so*)
  if(SHEARCELL_CLANGXX AND SHEARCELL_CLANG AND SHEARCELL_LIBOMP)
    set(CMAKE_C_COMPILER ${SHEARCELL_CLANG})
    set(CMAKE_CXX_COMPILER ${SHEARCELL_CLANGXX})
  endif()
endif()
project(shearcell VERSION 0.1.0 LANGUAGES C CXX)
# For scripts (tools/setup.sh, tests/check_same_bits.sh): which compilers this build uses.
set(SHEARCELL_COMPILER_ID ${CMAKE_CXX_COMPILER_ID} CACHE INTERNAL "")
set(SHEARCELL_C_COMPILER ${CMAKE_C_COMPILER} CACHE INTERNAL "")
set(SHEARCELL_CXX_COMPILER ${CMAKE_CXX_COMPILER} CACHE INTERNAL "")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Determinism contract (SPEC.md §3): IEEE arithmetic exactly as written.
# -O3 for speed, never fast-math, no floating-point contraction into FMAs.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic -Wshadow
                    -Wconversion -Wno-sign-conversion)

# AddressSanitizer + UndefinedBehaviorSanitizer, for the fuzzer (tests/fuzz.py): a build of its
# own, e.g. cmake -B build-asan -DSHEARCELL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo.
option(SHEARCELL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SHEARCELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# Build identity recorded in run outputs and checkpoints: SPEC.md §3.6. Version, compiler
# and flags are fixed at configure time; the commit is read at every build.
configure_file(core/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/build_info.hpp @ONLY)
add_custom_target(build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/build_commit.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_commit.hpp
  COMMENT "Reading the sources' commit")

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(replay)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
