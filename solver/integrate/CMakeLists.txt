target_sources(perisif_core PRIVATE integrate.cpp)
