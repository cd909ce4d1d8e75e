cmake_minimum_required(VERSION 3.20)
# Clang when it is installed and no compiler was asked for (CC/CXX, -DCMAKE_CXX_COMPILER): the
# same sources give the same bits with GCC and Clang (ctest same_bits), and Clang's step is
# the faster on the paper's cell (tools/README.md: GCC spills registers in the pair pass, and
# libgomp's barriers cost more than libomp's).
if(NOT DEFINED CMAKE_CXX_COMPILER AND NOT DEFINED ENV{CXX} AND NOT DEFINED ENV{CC} AND
   NOT DEFINED CMAKE_TOOLCHAIN_FILE)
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

# -O3 for speed. The determinism contract (SPEC.md §3: IEEE arithmetic exactly as written,
# never fast-math, no contraction into FMAs) is a PUBLIC property of the core target
# (core/CMakeLists.txt): whatever links the engine compiles with it, and core/fp_contract.hpp
# refuses a build that defines it away.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(SHEARCELL_FP_FLAGS -ffp-contract=off -fno-fast-math)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# The engine alone (core, the config reader and tests/aarch64's scene-hash driver), for a
# cross build with no HDF5, zstd or CLI of the target's own (tests/aarch64/check_aarch64.sh).
option(SHEARCELL_ENGINE_ONLY "Build the engine and the scene-hash driver only" OFF)

# AddressSanitizer + UndefinedBehaviorSanitizer, for the fuzzer (tests/fuzz.py): a build of its
# own, e.g. cmake -B build-asan -DSHEARCELL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo.
option(SHEARCELL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SHEARCELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
if(SHEARCELL_ENGINE_ONLY)
  # The host's header-only toml++ and xxHash (inlined), without the host's /usr/include.
  set(host_headers ${CMAKE_BINARY_DIR}/host_headers)
  file(MAKE_DIRECTORY ${host_headers})
  file(CREATE_LINK /usr/include/toml++ ${host_headers}/toml++ SYMBOLIC)
  file(CREATE_LINK /usr/include/xxhash.h ${host_headers}/xxhash.h SYMBOLIC)
  add_library(shearcell_host_headers INTERFACE)
  target_include_directories(shearcell_host_headers SYSTEM INTERFACE ${host_headers})
  add_library(tomlplusplus::tomlplusplus ALIAS shearcell_host_headers)
  # xxHash's implementation from its header, compiled for the target (its own code: -w).
  file(WRITE ${host_headers}/xxhash_impl.c
       "#define XXH_STATIC_LINKING_ONLY\n#define XXH_IMPLEMENTATION\n#include \"xxhash.h\"\n")
  add_library(shearcell_xxhash STATIC ${host_headers}/xxhash_impl.c)
  target_compile_options(shearcell_xxhash PRIVATE -w)
  target_link_libraries(shearcell_xxhash PUBLIC shearcell_host_headers)
  add_library(PkgConfig::XXHASH ALIAS shearcell_xxhash)
else()
  find_package(tomlplusplus REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
endif()

# Build identity recorded in run outputs and checkpoints: SPEC.md §3.6. Version, compiler,
# build type and the flags the engine really compiles with are fixed at configure time; the
# commit is read at every build.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
list(JOIN SHEARCELL_FP_FLAGS " " fp_flags)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} ${fp_flags}" SHEARCELL_BUILD_FLAGS)
string(REGEX REPLACE " +" " " SHEARCELL_BUILD_FLAGS "${SHEARCELL_BUILD_FLAGS}")
if(CMAKE_BUILD_TYPE)
  set(SHEARCELL_BUILD_TYPE ${CMAKE_BUILD_TYPE})
else()
  set(SHEARCELL_BUILD_TYPE "no build type")
endif()
configure_file(core/model/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/build_info.hpp @ONLY)
add_custom_target(build_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/build_commit.hpp
          -P ${CMAKE_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_commit.hpp
  COMMENT "Reading the sources' commit")

add_subdirectory(core)
if(SHEARCELL_ENGINE_ONLY)
  add_subdirectory(tests/aarch64)
  return()
endif()
add_subdirectory(io)
add_subdirectory(replay)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
