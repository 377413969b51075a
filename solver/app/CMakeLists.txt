# The `perisif` program: the command line over the run driver (solver/simulation) and the
# verification campaign.
add_executable(perisif main.cpp)
target_link_libraries(perisif PRIVATE perisif_core perisif_verification CLI11::CLI11)
