target_sources(perisif_core PRIVATE run.cpp run_output.cpp post.cpp)
add_executable(perisif main.cpp)
target_link_libraries(perisif PRIVATE perisif_core perisif_verification CLI11::CLI11)
