# xabsl engine: C++17 library, xabsl-run trace driver, tests, fuzzer and the
# Python binding. Two modes:
#   standalone:   cmake -S runtime_cpp -B build/cpp -G Ninja
#   scikit-build: SKBUILD defined, builds the nanobind module _engine only.
cmake_minimum_required(VERSION 3.20)
project(xabsl_engine VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(XABSL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(XABSL_BUILD_TOOLS "Build xabsl-run, minimal_host and the benchmark" ON)
option(XABSL_BUILD_PYTHON "Build the nanobind Python module" OFF)
option(XABSL_BUILD_FUZZ "Build the libFuzzer loader target (clang++ only)" OFF)

if(DEFINED SKBUILD)
  set(XABSL_BUILD_PYTHON ON)
  set(XABSL_BUILD_TESTS OFF)
  set(XABSL_BUILD_TOOLS OFF)
endif()

if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(XABSL_WARNINGS -Wall -Wextra -Wpedantic)
endif()

add_library(xabsl_engine
  src/registry.cpp
  src/loader.cpp
  src/eval.cpp
  src/engine.cpp
  src/team.cpp
  src/state.cpp
  src/digest.cpp
)
add_library(xabsl::engine ALIAS xabsl_engine)
# Installed as xabsl::engine and xabsl::trace, the names used in the build tree.
set_target_properties(xabsl_engine PROPERTIES EXPORT_NAME engine)
# SHA-256 of intermediate code (LoadOptions::expectedSha256).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(xabsl_engine PRIVATE OpenSSL::Crypto)
target_include_directories(xabsl_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_options(xabsl_engine PRIVATE ${XABSL_WARNINGS})
target_compile_features(xabsl_engine PUBLIC cxx_std_17)  # consumers need C++17 for the headers
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Keep one dispatch jump per instruction body in the expression loop (eval.cpp).
  set_source_files_properties(src/eval.cpp PROPERTIES COMPILE_OPTIONS "-fno-gcse;-fno-crossjumping")
endif()

# Symbol table, input model and trace format shared by xabsl-run and the binding.
add_library(xabsl_trace src/trace/trace.cpp)
add_library(xabsl::trace ALIAS xabsl_trace)
target_link_libraries(xabsl_trace PUBLIC xabsl_engine)
set_target_properties(xabsl_trace PROPERTIES EXPORT_NAME trace)
target_compile_options(xabsl_trace PRIVATE ${XABSL_WARNINGS})

if(XABSL_BUILD_TOOLS)
  add_executable(xabsl-run tools/xabsl_run.cpp)
  target_link_libraries(xabsl-run PRIVATE xabsl_trace)
  add_executable(minimal_host tools/minimal_host.cpp)
  target_link_libraries(minimal_host PRIVATE xabsl_engine)
  add_executable(engine_bench tools/engine_bench.cpp)
  target_link_libraries(engine_bench PRIVATE xabsl_trace)
endif()

if(NOT DEFINED SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS xabsl_engine xabsl_trace EXPORT xabsl_engineTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/xabsl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(XABSL_BUILD_TOOLS)
    install(TARGETS xabsl-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  install(EXPORT xabsl_engineTargets NAMESPACE xabsl::
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/xabsl_engine)
  configure_package_config_file(cmake/xabsl_engineConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/xabsl_engineConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/xabsl_engine)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/xabsl_engineConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/xabsl_engineConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/xabsl_engineConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/xabsl_engine)
endif()

if(XABSL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(XABSL_BUILD_FUZZ)
  add_executable(fuzz_loader fuzz/fuzz_loader.cpp)
  target_link_libraries(fuzz_loader PRIVATE xabsl_trace)
  target_compile_options(fuzz_loader PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_loader PRIVATE -fsanitize=fuzzer,address,undefined)
  foreach(t xabsl_engine xabsl_trace)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  endforeach()
endif()

if(XABSL_BUILD_PYTHON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(nanobind CONFIG REQUIRED)
  # NOMINSIZE: the module is on the per-tick path of hosts that run many engines, so
  # it is optimized for speed (-O3) like the engine library, not for size (-Os).
  nanobind_add_module(_engine NB_STATIC NOMINSIZE python/engine_module.cpp)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(_engine PRIVATE -O3)
  endif()
  target_link_libraries(_engine PRIVATE xabsl_trace)
  install(TARGETS _engine LIBRARY DESTINATION xabsl/runtime)
  # The simulation's compiled kernels (xabsl.sim._kernels) live beside the engine's binding.
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../sim_cpp ${CMAKE_CURRENT_BINARY_DIR}/sim_cpp)
endif()
