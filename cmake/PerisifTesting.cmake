# perisif_add_test(NAME n LABELS unit|verification|campaign SOURCES ... [LIBS ...] [TIMEOUT s])
# One GoogleTest executable per call; every test in it carries the labels, so that
# `ctest -L unit` runs the fast ones, `-L verification` the quick cases and `-L campaign` the studies.
# NO_PRETTY_VALUES: a parameterised test is named by its generator only; otherwise ctest appends
# the parameter's bytes ("# GetParam() = 160-byte object <...>"), which change between builds.
include(GoogleTest)
function(perisif_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "LABELS;SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE PERISIF_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                PERISIF_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${T_NAME} NO_PRETTY_VALUES PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()
