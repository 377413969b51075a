target_sources(perisif_core PRIVATE lattice.cpp)
