# Closed-form reference solutions of linear elastic fracture mechanics: plain C++, built on
# mechanics/ alone, always built. Users write #include "analytical/analytical.hpp".
add_library(perisif_analytical STATIC analytical.cpp)
target_include_directories(perisif_analytical PUBLIC ${CMAKE_SOURCE_DIR}/reference)
target_link_libraries(perisif_analytical PUBLIC perisif_mechanics)
target_compile_features(perisif_analytical PUBLIC cxx_std_20)

perisif_add_test(NAME test_analytical LABELS unit SOURCES tests/test_analytical.cpp
                 LIBS perisif_analytical)
