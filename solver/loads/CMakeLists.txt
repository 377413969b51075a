target_sources(perisif_core PRIVATE loads.cpp)
