#pragma once
// Minimal RAII wrappers over the HDF5 C API for named datasets and attributes, used by History
// and (later) by checkpoint/restart. Names may contain '/': intermediate groups are created.
//
// H5Writer writes to "<path>.tmp" and renames it over <path> only in commit(), so an interrupted
// checkpoint never destroys the previous one. All errors throw std::runtime_error naming the
// file and the object; HDF5's own stderr error printing is suppressed and folded into the message.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace perisif::io {

// Row-major shape of a dataset; empty means 1-D with the vector's length.
using H5Shape = std::vector<std::size_t>;

class H5Writer {
public:
    explicit H5Writer(std::filesystem::path path);
    ~H5Writer(); // uncommitted: closes and deletes the tmp file
    H5Writer(const H5Writer&) = delete;
    H5Writer& operator=(const H5Writer&) = delete;

    // Chunked, shuffle + deflate compressed. shape's product must equal data.size().
    void write_dataset(std::string_view name, const std::vector<double>& data, H5Shape shape = {});
    void write_dataset(std::string_view name, const std::vector<std::uint8_t>& data,
                       H5Shape shape = {});
    void write_dataset(std::string_view name, const std::vector<std::int64_t>& data,
                       H5Shape shape = {});

    // Attributes on an existing object ("/" is the file itself). Strings are UTF-8 variable
    // length (h5py reads them as str). Pass integers as std::int64_t{...}.
    void write_attribute(std::string_view object, std::string_view key, std::string_view value);
    void write_attribute(std::string_view object, std::string_view key, const char* value) {
        write_attribute(object, key, std::string_view(value));
    }
    void write_attribute(std::string_view object, std::string_view key, double value);
    void write_attribute(std::string_view object, std::string_view key, std::int64_t value);
    void write_attribute(std::string_view object, std::string_view key,
                         const std::vector<std::string>& values);

    // Create a (possibly nested) group, e.g. to hang attributes on it before any dataset.
    void create_group(std::string_view name);

    // Close, fsync and rename the tmp file to the final path. No writes afterwards.
    void commit();

    const std::filesystem::path& path() const { return path_; }

private:
    template <class T>
    void write_dataset_impl(std::string_view name, const std::vector<T>& data, H5Shape shape);
    template <class Fn>
    void write_attribute_impl(std::string_view object, std::string_view key, Fn&& write);
    std::int64_t file_ = -1; // hid_t, kept opaque so users need no HDF5 headers
    std::filesystem::path path_;
    std::filesystem::path tmp_;
    bool committed_ = false;
};

class H5Reader {
public:
    explicit H5Reader(std::filesystem::path path);
    ~H5Reader();
    H5Reader(const H5Reader&) = delete;
    H5Reader& operator=(const H5Reader&) = delete;

    bool has(std::string_view name) const; // a dataset or group at this path
    bool has_attribute(std::string_view object, std::string_view key) const;
    H5Shape shape(std::string_view name) const;

    // T in {double, std::uint8_t, std::int64_t}. The stored type must be of the same kind
    // (float for double; an integer of the same size and signedness otherwise): reading
    // flags as doubles or clipping int64 into uint8 would hide a mismatched checkpoint.
    template <class T>
    std::vector<T> read_dataset(std::string_view name) const;

    std::string read_string_attribute(std::string_view object, std::string_view key) const;
    double read_double_attribute(std::string_view object, std::string_view key) const;
    std::int64_t read_int_attribute(std::string_view object, std::string_view key) const;
    std::vector<std::string> read_strings_attribute(std::string_view object,
                                                    std::string_view key) const;
    std::vector<std::string> attribute_names(std::string_view object) const;

    const std::filesystem::path& path() const { return path_; }

private:
    std::int64_t file_ = -1;
    std::filesystem::path path_;
};

extern template std::vector<double> H5Reader::read_dataset<double>(std::string_view) const;
extern template std::vector<std::uint8_t>
    H5Reader::read_dataset<std::uint8_t>(std::string_view) const;
extern template std::vector<std::int64_t>
    H5Reader::read_dataset<std::int64_t>(std::string_view) const;

} // namespace perisif::io
