# One scene's run (run_scene: model, loads, the dynamic or quasi-static loop, J, checkpoints),
# its output files, and `perisif post` (another code's frames through the same post-processing).
target_sources(perisif_core PRIVATE run.cpp run_output.cpp post.cpp)
