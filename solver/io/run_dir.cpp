#include "io/run_dir.hpp"

#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/std.h>

namespace perisif::io {
namespace fs = std::filesystem;

namespace {

// Partial directories owned by live RunDirectory objects of this process. A partial with our
// pid that is not listed here is stale (a crashed earlier process reusing the pid, as happens
// in containers) and may be deleted.
struct PartialRegistry {
    std::mutex mutex;
    std::set<fs::path> paths;
};
PartialRegistry& registry() {
    static PartialRegistry r;
    return r;
}

fs::path sibling(const fs::path& dir, std::string_view suffix) {
    fs::path p = dir;
    p += suffix;
    return p;
}

std::string describe(RunDirState s) {
    switch (s) {
    case RunDirState::absent:
        return "absent";
    case RunDirState::empty:
        return "empty";
    case RunDirState::succeeded:
        return "holds a completed run (result.json)";
    case RunDirState::failed:
        return "holds a failed run";
    case RunDirState::foreign:
        return "is a non-empty directory that is not a run directory";
    case RunDirState::not_a_directory:
        return "exists and is not a directory";
    }
    return "?";
}

// Atomically swaps two directory entries (Linux renameat2). False if the filesystem or kernel
// does not support it; throws for any other error.
bool exchange(const fs::path& a, const fs::path& b) {
#ifdef RENAME_EXCHANGE
    if (::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) return true;
    if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) return false;
    throw RunDirError(fmt::format("cannot replace {} by {}: {}", b, a, std::strerror(errno)));
#else
    (void)a;
    (void)b;
    return false;
#endif
}

// Refusing to commit keeps the partial directory: it holds the only copy of the results.
[[noreturn]] void refuse_commit(bool& keep, const fs::path& dest, const fs::path& partial,
                                std::string_view why) {
    keep = true;
    throw RunDirError(fmt::format("cannot commit run directory {}: {}; the results are left in {}",
                                  dest, why, partial));
}

} // namespace

RunDirState inspect_run_dir(const fs::path& dir) {
    std::error_code ec;
    const auto st = fs::status(dir, ec);
    if (st.type() == fs::file_type::not_found) return RunDirState::absent;
    if (ec) throw RunDirError(fmt::format("cannot inspect {}: {}", dir, ec.message()));
    if (st.type() != fs::file_type::directory) return RunDirState::not_a_directory;
    if (fs::exists(dir / RunDirectory::failed_marker, ec)) return RunDirState::failed;
    if (fs::exists(dir / RunDirectory::result_file, ec)) return RunDirState::succeeded;
    const bool empty = fs::is_empty(dir, ec);
    if (ec) throw RunDirError(fmt::format("cannot inspect {}: {}", dir, ec.message()));
    return empty ? RunDirState::empty : RunDirState::foreign;
}

RunDirectory::RunDirectory(fs::path dir, bool force) : force_(force) {
    std::error_code ec;
    target_ = fs::absolute(dir, ec).lexically_normal();
    if (ec) throw RunDirError(fmt::format("cannot use run directory {}: {}", dir, ec.message()));
    if (!target_.has_filename()) target_ = target_.parent_path(); // "out/" -> "out"
    if (target_ == target_.root_path())
        throw RunDirError(fmt::format("cannot use {} as a run directory", target_));

    const fs::path parent = target_.parent_path();
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent))
        throw RunDirError(fmt::format("cannot create run directory {}: cannot create {}: {}",
                                      target_, parent,
                                      ec ? ec.message() : std::string("not a directory")));

    const RunDirState state = inspect_run_dir(target_);
    if (state == RunDirState::not_a_directory || state == RunDirState::foreign)
        throw RunDirError(
            fmt::format("cannot use run directory {}: it {}", target_, describe(state)));
    if (!force && (state == RunDirState::succeeded || state == RunDirState::failed))
        throw RunDirError(fmt::format("run directory {} {}; not overwritten without --force",
                                      target_, describe(state)));

    partial_ = sibling(target_, fmt::format(".partial-{}", ::getpid()));
    {
        auto& reg = registry();
        std::lock_guard lock(reg.mutex);
        if (reg.paths.contains(partial_))
            throw RunDirError(fmt::format("run directory {} is already being written by this "
                                          "process",
                                          target_));
        if (fs::exists(partial_, ec)) fs::remove_all(partial_, ec); // stale, see PartialRegistry
        // Creating the partial directory is the writability check: it needs exactly the
        // permission the final rename needs (write access to DIR's parent).
        if (!fs::create_directory(partial_, ec) || ec)
            throw RunDirError(fmt::format("cannot create run directory {}: cannot create {}: {}",
                                          target_, partial_,
                                          ec ? ec.message() : std::string("already exists")));
        reg.paths.insert(partial_);
    }
}

RunDirectory::~RunDirectory() {
    std::error_code ec;
    if (!committed_ && !keep_) fs::remove_all(partial_, ec);
    auto& reg = registry();
    std::lock_guard lock(reg.mutex);
    reg.paths.erase(partial_);
}

void RunDirectory::require_result_file() const {
    if (committed_)
        throw std::logic_error(fmt::format("run directory {} committed twice", target_));
    std::error_code ec;
    if (!fs::is_regular_file(partial_ / result_file, ec))
        throw std::logic_error(fmt::format("run directory {}: commit without {} in {}", target_,
                                           result_file, partial_));
}

// Moves the partial directory to `dest`. Existing completed runs there are replaced only if
// allowed; on any refusal or failure the partial directory is kept and named in the error.
void RunDirectory::install(const fs::path& dest, bool replace_succeeded, bool replace_failed) {
    const auto refuse = [&](std::string_view why) { refuse_commit(keep_, dest, partial_, why); };
    RunDirState state = RunDirState::foreign;
    try {
        state = inspect_run_dir(dest);
    } catch (const RunDirError& e) {
        refuse(e.what());
    }
    std::error_code ec;
    switch (state) {
    case RunDirState::absent:
    case RunDirState::empty: // POSIX rename replaces an empty directory
        fs::rename(partial_, dest, ec);
        if (ec) refuse(ec.message());
        break;
    case RunDirState::succeeded:
    case RunDirState::failed: {
        const bool allowed = state == RunDirState::succeeded ? replace_succeeded : replace_failed;
        if (!allowed)
            refuse(fmt::format("it {} (written meanwhile by another run?)", describe(state)));
        bool swapped = false;
        try {
            swapped = exchange(partial_, dest);
        } catch (const RunDirError& e) {
            refuse(e.what());
        }
        // After the exchange the partial path holds the old run; otherwise move the old run
        // aside first. Either way the old run is deleted only once the new one is in place.
        fs::path old = partial_;
        if (!swapped) {
            old = sibling(dest, fmt::format(".old-{}", ::getpid()));
            fs::remove_all(old, ec);
            fs::rename(dest, old, ec);
            if (ec) refuse(fmt::format("cannot move the old run aside: {}", ec.message()));
            fs::rename(partial_, dest, ec);
            if (ec) {
                std::error_code ignored;
                fs::rename(old, dest, ignored); // put the old run back
                refuse(ec.message());
            }
        }
        fs::remove_all(old, ec); // best effort: the new run is already complete in place
        break;
    }
    case RunDirState::foreign:
    case RunDirState::not_a_directory:
        refuse(fmt::format("it {}", describe(state)));
    }
    committed_ = true;
    fsync_path(dest.parent_path());
}

void RunDirectory::commit() {
    require_result_file();
    install(target_, force_, force_);
}

fs::path RunDirectory::commit_failed() {
    require_result_file();
    {
        std::ofstream marker(partial_ / failed_marker);
        marker << "This run failed; see " << result_file << ".\n";
        if (!marker) throw RunDirError(fmt::format("cannot write {}", partial_ / failed_marker));
    }
    RunDirState state = RunDirState::foreign;
    try {
        state = inspect_run_dir(target_);
    } catch (const RunDirError&) {
        state = RunDirState::foreign; // unreadable: treat as something not to touch
    }
    const fs::path dest = state == RunDirState::succeeded ? sibling(target_, ".failed") : target_;
    install(dest, false, true);
    return dest;
}

double peak_rss_bytes() {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);) {
        if (!line.starts_with("VmHWM:")) continue;
        try {
            return std::stod(line.substr(6)) * 1024.0; // reported in kB
        } catch (const std::exception&) {
            break;
        }
    }
    rusage usage{};
    if (getrusage(RUSAGE_SELF, &usage) == 0 && usage.ru_maxrss > 0)
        return static_cast<double>(usage.ru_maxrss) * 1024.0; // kB on Linux
    return std::numeric_limits<double>::quiet_NaN();
}

} // namespace perisif::io
