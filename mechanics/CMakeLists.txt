# perisif_mechanics: the closed-form formulas of elasticity and fracture mechanics that the solver,
# the references and the verification cases share (elastic constants, wave speeds, geometry
# factors, moving-crack functions, the maximum-hoop-stress kink). Plain C++, no project dependencies, the bottom of the build.
# Users write #include "mechanics/elastic.hpp".
add_library(perisif_mechanics STATIC src/elastic.cpp src/geometry_factors.cpp src/moving_crack.cpp)
target_include_directories(perisif_mechanics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(perisif_mechanics PUBLIC cxx_std_20)

perisif_add_test(NAME test_mechanics LABELS unit SOURCES tests/test_mechanics.cpp LIBS perisif_mechanics)
