target_sources(perisif_core PRIVATE fracture.cpp)
