find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

set(XABSL_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
# tiny_soccer's reference outputs: the repository's one copy, which the Python tests read too.
get_filename_component(XABSL_TINY_SOCCER ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/fixtures/tiny_soccer/expected ABSOLUTE)
if(NOT EXISTS ${XABSL_TINY_SOCCER}/tiny_soccer.ic)
  message(FATAL_ERROR "test fixture missing: ${XABSL_TINY_SOCCER}/tiny_soccer.ic")
endif()

add_executable(engine_tests
  test_worked_example.cpp
  test_semantics.cpp
  test_team.cpp
  test_loader.cpp
  test_api.cpp
  test_fixture_traces.cpp
  test_compat.cpp
  test_state.cpp
  test_embedding.cpp
)
target_link_libraries(engine_tests PRIVATE xabsl_trace GTest::gtest_main Threads::Threads)
target_compile_definitions(engine_tests PRIVATE XABSL_TEST_DATA="${XABSL_TEST_DATA}"
  XABSL_TINY_SOCCER="${XABSL_TINY_SOCCER}")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 30)

# The interpreter's portable form (a switch instead of computed goto, as compilers other than
# GCC and Clang build it) against the semantics tests and the reference traces.
get_target_property(XABSL_ENGINE_SOURCES xabsl_engine SOURCES)
list(TRANSFORM XABSL_ENGINE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
add_library(xabsl_engine_switch STATIC ${XABSL_ENGINE_SOURCES} ${PROJECT_SOURCE_DIR}/src/trace/trace.cpp)
target_compile_definitions(xabsl_engine_switch PUBLIC XABSL_NO_COMPUTED_GOTO)
target_include_directories(xabsl_engine_switch PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(xabsl_engine_switch PRIVATE OpenSSL::Crypto)
target_compile_features(xabsl_engine_switch PUBLIC cxx_std_17)
add_executable(engine_tests_switch test_semantics.cpp test_fixture_traces.cpp test_worked_example.cpp)
target_link_libraries(engine_tests_switch PRIVATE xabsl_engine_switch GTest::gtest_main Threads::Threads)
target_compile_definitions(engine_tests_switch PRIVATE XABSL_TEST_DATA="${XABSL_TEST_DATA}"
  XABSL_TINY_SOCCER="${XABSL_TINY_SOCCER}")
gtest_discover_tests(engine_tests_switch DISCOVERY_TIMEOUT 30 TEST_PREFIX "switch.")

# Separate binary: it replaces the global operator new to count allocations.
add_executable(alloc_tests test_no_allocation.cpp)
target_link_libraries(alloc_tests PRIVATE xabsl_trace GTest::gtest_main)
target_compile_definitions(alloc_tests PRIVATE XABSL_TEST_DATA="${XABSL_TEST_DATA}"
  XABSL_TINY_SOCCER="${XABSL_TINY_SOCCER}")
gtest_discover_tests(alloc_tests DISCOVERY_TIMEOUT 30)

# The real xabsl-run binary against all 8 reference traces.
if(TARGET xabsl-run)
  foreach(agent soccer striker_test)
    foreach(seed 1 2)
      foreach(hold 1 30)
        add_test(NAME xabsl_run.${agent}.seed${seed}.hold${hold}
          COMMAND ${CMAKE_COMMAND}
            -DRUN=$<TARGET_FILE:xabsl-run>
            -DIC=${XABSL_TINY_SOCCER}/tiny_soccer.ic
            -DAGENT=${agent} -DSEED=${seed} -DHOLD=${hold}
            -DEXPECTED=${XABSL_TINY_SOCCER}/${agent}.seed${seed}.hold${hold}.txt
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/trace.${agent}.seed${seed}.hold${hold}.txt
            -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_trace.cmake)
      endforeach()
    endforeach()
  endforeach()
  add_test(NAME xabsl_run.exit_codes
    COMMAND ${CMAKE_COMMAND} -DRUN=$<TARGET_FILE:xabsl-run> -DTINY_SOCCER=${XABSL_TINY_SOCCER}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes.cmake)
  add_test(NAME minimal_host COMMAND minimal_host)
endif()

# install() + find_package(xabsl_engine) from a separate project.
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
