# The LAMMPS inputs of the suite's scenes (README.md): the generator library, its program and
# its tests; the physical cross-check with LAMMPS itself carries the ctest label `lammps`.
add_library(perisif_lammps STATIC lammps_input.cpp)
target_include_directories(perisif_lammps PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(perisif_lammps PUBLIC perisif_core)

add_executable(perisif_lammps_input lammps_input_main.cpp)
target_link_libraries(perisif_lammps_input PRIVATE perisif_lammps CLI11::CLI11)

add_executable(perisif_compare_fields compare_fields.cpp)
target_link_libraries(perisif_compare_fields PRIVATE perisif_io CLI11::CLI11)

add_executable(perisif_lammps_replay replay.cpp)
target_link_libraries(perisif_lammps_replay PRIVATE perisif_lammps CLI11::CLI11)

perisif_add_test(NAME test_lammps_input LABELS unit SOURCES tests/test_lammps_input.cpp
                 LIBS perisif_lammps)
# Runs LAMMPS (Debian's `lammps` package): label `lammps`, not part of `unit|verification`.
perisif_add_test(NAME test_lammps_run LABELS lammps SOURCES tests/test_lammps_run.cpp
                 LIBS perisif_io TIMEOUT 1200)
add_dependencies(test_lammps_run perisif perisif_lammps_input perisif_lammps_replay)
# The report's section on these cross-checks (reports/perisif_report/lammps.py).
add_test(NAME report.lammps_section COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/reports/tests/test_lammps_section.py)
set_tests_properties(report.lammps_section PROPERTIES LABELS unit TIMEOUT 300)
