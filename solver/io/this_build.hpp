#pragma once
// The build stamp of the program being compiled, from its generated build_info.hpp (included
// only by programs, so that the libraries do not recompile when the commit changes).
#include "io/json_result.hpp"
#include "perisif/build_info.hpp"

namespace perisif::io {

inline BuildStamp this_build() {
    return {build_info::git_commit, build_info::results_fingerprint, build_info::build_type,
            build_info::compiler};
}

} // namespace perisif::io
