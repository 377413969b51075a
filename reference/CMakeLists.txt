# Analytical solutions (plain C++, always built) and the deal.II finite-element references.
add_subdirectory(analytical)
if(PERISIF_WITH_DEALII)
  add_subdirectory(fem)
endif()
