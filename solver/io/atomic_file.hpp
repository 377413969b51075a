#pragma once
// Atomic file replacement: write "<path>.tmp", flush it to disk, rename it over <path>.
// A reader (ParaView, a plotting script, a restart) therefore sees either the old file or the
// complete new one, never a half-written one, even if the run is killed mid-write.
#include <filesystem>
#include <string_view>

namespace perisif::io {

// The scratch name used while <path> is being written: path + ".tmp".
std::filesystem::path tmp_path_for(const std::filesystem::path& path);

// Flush a finished tmp file to disk, rename it to `path` and flush the directory entry.
// Throws std::runtime_error naming `path`; the tmp file is removed on failure.
void commit_tmp_file(const std::filesystem::path& tmp, const std::filesystem::path& path);

// Write `content` to `path` atomically (tmp + rename). Throws std::runtime_error naming `path`.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// fsync a file or directory; best effort (errors are ignored: data is already written).
void fsync_path(const std::filesystem::path& path) noexcept;

} // namespace perisif::io
