# Writes build_info.hpp from the current git state at every build (cmake -P, run by the
# perisif_build_info target): the commit in result.json is then the one the binary was built
# from, not the one CMake was configured at. configure_file rewrites the header only when its
# content changes, so an unchanged commit recompiles nothing.
# Inputs: SRC (source dir), OUT (header), TEMPLATE, and PROJECT_VERSION, CMAKE_BUILD_TYPE,
# CMAKE_CXX_COMPILER_ID, CMAKE_CXX_COMPILER_VERSION, CMAKE_SOURCE_DIR passed through.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE PERISIF_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE PERISIF_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PERISIF_GIT_COMMIT)
  set(PERISIF_GIT_COMMIT "unknown")
elseif(PERISIF_GIT_DIRTY)
  string(APPEND PERISIF_GIT_COMMIT "-dirty")
endif()
# In script mode CMake sets CMAKE_SOURCE_DIR to the working directory: take ours.
set(CMAKE_SOURCE_DIR ${SRC})
configure_file(${TEMPLATE} ${OUT} @ONLY)
