# One scene's run (run.cpp's Simulation: setup, the dynamic or quasi-static loop, record, write),
# its output files, and `perisif post` (another code's frames through the same post-processing).
target_sources(perisif_core PRIVATE run.cpp run_output.cpp post.cpp)
