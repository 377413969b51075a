# The deal.II finite-element references (docs/theory.md §7): perisif_fem_edge_crack (static edge
# crack, docs/scenes.md §1), perisif_fem_kalthoff (elastodynamic Kalthoff–Winkler, both loads, with
# the LEFM initiation of docs/theory.md §9, docs/scenes.md §2), perisif_fem_pressurized and
# perisif_fem_pressurized_ramps (the pressurised centre crack, static and under the ramp-hold
# loads, docs/scenes.md §3).
#
# deal.II is kept in few translation units (fem_common, static_crack, elastodynamics), because
# its headers compile slowly; everything else (mains, scene adapter, tests) sees only the plain
# structs of fem_problem.hpp.
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)
# Debian's deal.II config does not import its library targets by itself.
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG})
endif()

# Not DEAL_II_SETUP_TARGET: it would add deal.II's own flags (-std=c++17, -g -O2) on top of the
# project's C++20 Release flags. The release library, its include directories and NDEBUG (which
# deal.II's release configuration defines) are what the macro would give us.
add_library(perisif_fem STATIC fem_common.cpp static_crack.cpp elastodynamics.cpp scene_adapter.cpp fem_json.cpp
                               run_support.cpp)
target_include_directories(perisif_fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(perisif_fem SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(perisif_fem PRIVATE NDEBUG)
target_link_libraries(perisif_fem PUBLIC perisif_mechanics perisif_scene perisif_io_json nlohmann_json::nlohmann_json fmt::fmt
                                         PkgConfig::TOMLPP CLI11::CLI11
                                  PRIVATE ${DEAL_II_TARGET_RELEASE})

add_executable(perisif_fem_edge_crack edge_crack_main.cpp)
target_link_libraries(perisif_fem_edge_crack PRIVATE perisif_fem)
add_executable(perisif_fem_kalthoff kalthoff_main.cpp)
target_link_libraries(perisif_fem_kalthoff PRIVATE perisif_fem)
add_executable(perisif_fem_pressurized pressurized_main.cpp)
target_link_libraries(perisif_fem_pressurized PRIVATE perisif_fem)
add_executable(perisif_fem_pressurized_ramps pressurized_ramps_main.cpp)
target_link_libraries(perisif_fem_pressurized_ramps PRIVATE perisif_fem)

add_subdirectory(tests)
