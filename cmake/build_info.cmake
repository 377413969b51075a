# Writes build_info.hpp from the current git state at every build (cmake -P, run by the
# perisif_build_info target): the commit in result.json is then the one the binary was built
# from, not the one CMake was configured at. configure_file rewrites the header only when its
# content changes, so an unchanged commit recompiles nothing.
# Inputs: SRC (source dir), OUT (header), TEMPLATE, and PROJECT_VERSION, CMAKE_BUILD_TYPE,
# CMAKE_CXX_COMPILER_ID, CMAKE_CXX_COMPILER_VERSION, CMAKE_SOURCE_DIR, PERISIF_FLAGS passed through.
#
# The results fingerprint: SHA-256 over the content of every source that can change a result
# (solver/ and reference/ outside their tests/ and their Markdown documents, cmake/, every
# CMakeLists.txt, the presets), the compiler, the build type and the compile flags (with
# -march=native, the build machine's CPU model too). A campaign reuses a run only when the run
# was written by a build of the same fingerprint, so any edit of the solver or a reference,
# committed or not, reruns it; an edit of a check, a scene comment, a document or the report does
# not.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE PERISIF_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE PERISIF_GIT_DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PERISIF_GIT_COMMIT)
  set(PERISIF_GIT_COMMIT "unknown")
elseif(PERISIF_GIT_DIRTY)
  string(APPEND PERISIF_GIT_COMMIT "-dirty")
endif()
file(GLOB_RECURSE PERISIF_RESULT_SOURCES RELATIVE ${SRC}
     ${SRC}/solver/* ${SRC}/reference/* ${SRC}/cmake/* ${SRC}/CMakeLists.txt
     ${SRC}/*/CMakeLists.txt ${SRC}/CMakePresets.json)
list(FILTER PERISIF_RESULT_SOURCES EXCLUDE REGEX "(^|/)tests/")
list(FILTER PERISIF_RESULT_SOURCES EXCLUDE REGEX "\\.md$") # documents (README.md) change no result
list(SORT PERISIF_RESULT_SOURCES)
set(PERISIF_FINGERPRINT_INPUT "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${PERISIF_FLAGS}\n")
if(PERISIF_FLAGS MATCHES "native" AND EXISTS /proc/cpuinfo)
  file(STRINGS /proc/cpuinfo PERISIF_CPU REGEX "^model name" LIMIT_COUNT 1)
  string(APPEND PERISIF_FINGERPRINT_INPUT "${PERISIF_CPU}\n")
endif()
foreach(f IN LISTS PERISIF_RESULT_SOURCES)
  file(SHA256 ${SRC}/${f} h)
  string(APPEND PERISIF_FINGERPRINT_INPUT "${f} ${h}\n")
endforeach()
string(SHA256 PERISIF_RESULTS_FINGERPRINT "${PERISIF_FINGERPRINT_INPUT}")
string(SUBSTRING ${PERISIF_RESULTS_FINGERPRINT} 0 16 PERISIF_RESULTS_FINGERPRINT)
# In script mode CMake sets CMAKE_SOURCE_DIR to the working directory: take ours.
set(CMAKE_SOURCE_DIR ${SRC})
configure_file(${TEMPLATE} ${OUT} @ONLY)
