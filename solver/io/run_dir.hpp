#pragma once
// Run directories that are either complete or absent.
//
// A run writes into "<DIR>.partial-<pid>" beside DIR; commit() renames it to DIR. A directory
// holding result.json is a completed run and is never replaced unless force=true, and even then
// only inside commit() (atomic exchange where the filesystem supports it, otherwise rename old
// away / rename new in / delete old), so a crash or failure never leaves a half-written result
// over an earlier one. Every commit requires result.json in the partial directory.
//
// Failed runs write a result.json saying so and call commit_failed(): that adds a FAILED marker
// and commits to DIR unless DIR holds a successful run, in which case it goes to "<DIR>.failed"
// (a failure never replaces a good result, even with force).
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace perisif::io {

// DIR cannot be created, written or replaced. Callers map it to exit status 2.
class RunDirError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class RunDirState {
    absent,          // nothing there
    empty,           // an empty directory (replaced without force)
    succeeded,       // holds result.json, no FAILED marker
    failed,          // holds the FAILED marker of commit_failed()
    foreign,         // a non-empty directory without result.json: never touched, even with force
    not_a_directory, // a file or other non-directory
};
RunDirState inspect_run_dir(const std::filesystem::path& dir); // RunDirError if unreadable

class RunDirectory {
public:
    static constexpr std::string_view result_file = "result.json";
    static constexpr std::string_view failed_marker = "FAILED";

    // Creates DIR's parent if needed and the partial directory, so an unwritable location is
    // reported (RunDirError) before the run starts; also refuses an existing completed run
    // (unless force) or a foreign directory.
    explicit RunDirectory(std::filesystem::path dir, bool force = false);
    ~RunDirectory(); // uncommitted and not kept: deletes the partial directory
    RunDirectory(const RunDirectory&) = delete;
    RunDirectory& operator=(const RunDirectory&) = delete;

    // Where the run writes now (the partial directory), and a file inside it.
    const std::filesystem::path& path() const { return partial_; }
    std::filesystem::path file(std::string_view name) const { return partial_ / name; }
    // DIR, where the run lands on commit (absolute, normalised).
    const std::filesystem::path& target() const { return target_; }

    // Successful run. RunDirError if DIR cannot be replaced (the partial directory is then
    // kept and named in the message); std::logic_error without result.json or when repeated.
    void commit();
    // Failed run: returns where it was committed (DIR or DIR.failed). Same errors as commit().
    std::filesystem::path commit_failed();
    // Leave the partial directory in place when this object is destroyed uncommitted.
    void keep_partial() { keep_ = true; }
    bool committed() const { return committed_; }

private:
    void require_result_file() const;
    void install(const std::filesystem::path& dest, bool replace_succeeded, bool replace_failed);
    std::filesystem::path target_;
    std::filesystem::path partial_;
    bool force_ = false;
    bool committed_ = false;
    bool keep_ = false;
};

// Peak resident set size of this process (VmHWM of /proc/self/status, else getrusage), in
// bytes; NaN if neither is available.
double peak_rss_bytes();

} // namespace perisif::io
