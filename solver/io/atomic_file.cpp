#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/std.h>

namespace perisif::io {

std::filesystem::path tmp_path_for(const std::filesystem::path& path) {
    std::filesystem::path tmp = path;
    tmp += ".tmp";
    return tmp;
}

void fsync_path(const std::filesystem::path& path) noexcept {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

void commit_tmp_file(const std::filesystem::path& tmp, const std::filesystem::path& path) {
    // Without the fsync a crash shortly after the rename can leave an empty file on ext4/xfs.
    fsync_path(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(
            fmt::format("cannot write {}: rename from {} failed: {}", path, tmp, ec.message()));
    }
    const auto dir = path.parent_path();
    fsync_path(dir.empty() ? std::filesystem::path(".") : dir);
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
    const auto tmp = tmp_path_for(path);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw std::runtime_error(fmt::format("cannot write {}: cannot create {}: {}", path, tmp,
                                                 std::strerror(errno)));
        out.write(content.data(), static_cast<std::streamsize>(content.size()));
        out.close();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw std::runtime_error(fmt::format("cannot write {}: write to {} failed", path, tmp));
        }
    }
    commit_tmp_file(tmp, path);
}

} // namespace perisif::io
