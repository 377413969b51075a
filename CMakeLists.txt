cmake_minimum_required(VERSION 3.25)
project(PeriSIF VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: every speed figure this project reports comes from an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PERISIF_WITH_DEALII "Build the deal.II finite-element references" ON)
option(PERISIF_NATIVE "Tune for the build machine (-march=native)" ON)

# -fno-math-errno lets g++ vectorise sqrt in the bond loops; the fast-math flags are deliberately not used:
# they would let the compiler drop the NaN/Inf checks that stop a diverging run.
add_compile_options(-Wall -Wextra -fno-math-errno)
if(PERISIF_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Provenance compiled into every program and written into every result.json: regenerated at
# every build (cmake/build_info.cmake), so that the commit is the one built, not configured.
set(PERISIF_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/perisif/build_info.hpp)
get_directory_property(PERISIF_COMPILE_OPTIONS COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" PERISIF_BUILD_TYPE_UPPER)
string(JOIN " " PERISIF_FLAGS ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${PERISIF_BUILD_TYPE_UPPER}}
       ${PERISIF_COMPILE_OPTIONS})
set(PERISIF_BUILD_INFO_ARGS
    -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${PERISIF_BUILD_INFO}
    -DTEMPLATE=${CMAKE_SOURCE_DIR}/cmake/build_info.hpp.in
    -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
    -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION}
    -DCMAKE_SOURCE_DIR=${CMAKE_SOURCE_DIR} "-DPERISIF_FLAGS=${PERISIF_FLAGS}")
execute_process(COMMAND ${CMAKE_COMMAND} ${PERISIF_BUILD_INFO_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake)
add_custom_target(perisif_build_info
                  COMMAND ${CMAKE_COMMAND} ${PERISIF_BUILD_INFO_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
                  BYPRODUCTS ${PERISIF_BUILD_INFO}
                  COMMENT "build_info.hpp from the git state")

enable_testing()
include(cmake/PerisifTesting.cmake)

add_subdirectory(mechanics)
add_subdirectory(reference)
add_subdirectory(solver)
add_subdirectory(verification)
add_subdirectory(benchmarks)

# Include layers: no folder includes a higher one (ci/include_layers.py prints the graph).
add_test(NAME build.include_layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/ci/include_layers.py ${CMAKE_SOURCE_DIR})
set_tests_properties(build.include_layers PROPERTIES LABELS unit TIMEOUT 60)

# The report generator's own test (Debian's Python sees matplotlib and h5py; see README).
add_test(NAME report.generator COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/reports/tests/test_report.py)
set_tests_properties(report.generator PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME report.accuracy_cost COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/reports/tests/test_accuracy_cost.py)
set_tests_properties(report.accuracy_cost PROPERTIES LABELS unit TIMEOUT 300)
# The page in headless Chromium (ci/setup installs Debian's chromium): every image loads, a screenshot.
add_test(NAME report.browser COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/reports/tests/test_browser.py)
set_tests_properties(report.browser PROPERTIES LABELS unit TIMEOUT 600)

# The quick verification campaign: every case at coarse resolution with its checks (README's
# main job runs the same command). The full studies: label `campaign`.
add_test(NAME verification.campaign_quick
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/tests/check_campaign.py $<TARGET_FILE:perisif>
                 ${CMAKE_BINARY_DIR}/campaign-quick ${CMAKE_SOURCE_DIR}/verification/known_shortfalls.toml
                 --threads 2)
set_tests_properties(verification.campaign_quick PROPERTIES LABELS verification TIMEOUT 1800)
# A campaign interrupted by SIGINT resumes without recomputing its finished runs.
add_test(NAME verification.campaign_resume
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/tests/check_resume.py $<TARGET_FILE:perisif>
                 ${CMAKE_BINARY_DIR}/campaign-resume)
set_tests_properties(verification.campaign_resume PROPERTIES LABELS verification TIMEOUT 1200)
# Campaign runs handed to a launcher template (a local stand-in for srun) and run two at once
# (three cheap quick cases: PD and deal.II runs, quasi-static and dynamic, failing runs):
# every run goes through the template, and neither the launcher nor --jobs changes a check value.
add_test(NAME verification.campaign_launcher
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/tests/check_launcher.py $<TARGET_FILE:perisif>
                 ${CMAKE_BINARY_DIR}/campaign-launcher edge_crack centre_crack
                 stability_time_step)
set_tests_properties(verification.campaign_launcher PROPERTIES LABELS verification TIMEOUT 900)
# A campaign on another model variant (--set on every PD run): the override reaches the runs, a
# bad key is refused before anything is written.
add_test(NAME verification.campaign_set
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/tests/check_campaign_set.py $<TARGET_FILE:perisif>
                 ${CMAKE_BINARY_DIR}/campaign-set stability_time_step material.kinematics linear)
set_tests_properties(verification.campaign_set PROPERTIES LABELS verification TIMEOUT 600)
# The dynamic PD runs of a campaign on 2 MPI ranks each (--ranks through an mpirun launcher):
# the same runs and check values as run directly.
if(PERISIF_WITH_MPI AND PERISIF_MPIRUN)
  add_test(NAME verification.campaign_ranks
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/verification/tests/check_campaign_ranks.py
                   $<TARGET_FILE:perisif> ${CMAKE_BINARY_DIR}/campaign-ranks centre_crack
                   stability_time_step)
  set_tests_properties(verification.campaign_ranks PROPERTIES LABELS verification TIMEOUT 600
                       PROCESSORS 2)
endif()
add_test(NAME campaign.full COMMAND perisif campaign full --out ${CMAKE_BINARY_DIR}/campaign-full)
set_tests_properties(campaign.full PROPERTIES LABELS campaign TIMEOUT 36000)
