target_sources(perisif_core PRIVATE model.cpp kernel.cpp)
