#pragma once
// Time series of scalar outputs (load, energy, J per contour, crack length...) kept in memory and
// written as HDF5:
//   /history                      group; attributes "columns" (names in insertion order),
//                                 "format" = "perisif-history", "format_version" = 1
//   /history/<name>               1-D float64 dataset per column, attribute "unit";
//                                 '/' in a name nests groups: "J/contour0/J1"
//   / (file attributes)           provenance strings set with set_attribute
// The write is atomic (path + ".tmp", then rename), so a run killed mid-write keeps the
// previous history file intact.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "io/h5_file.hpp"

namespace perisif::io {

class History {
public:
    struct Column {
        std::string name;
        std::string unit;
        std::vector<double> values;
    };

    // Names: '/'-separated, non-empty components, no "." or ".."; a name may not be both a
    // column and a group ("J" and "J/x"). A column added after rows exist is NaN for them.
    void add_column(std::string name, std::string unit);
    bool has_column(std::string_view name) const;

    // Sets a value of the row in progress (last call wins); unknown name: std::invalid_argument.
    void set(std::string_view name, double value);
    // Closes the row in progress: columns not set in it get NaN.
    void end_row();

    std::size_t rows() const { return rows_; }
    const std::vector<Column>& columns() const { return columns_; }
    const std::vector<double>& column(std::string_view name) const; // std::out_of_range
    const std::string& unit(std::string_view name) const;           // std::out_of_range

    void set_attribute(std::string key, std::string value);
    const std::map<std::string, std::string>& attributes() const { return attributes_; }

    // Writes the completed rows (a row in progress is not written). Throws std::runtime_error.
    void write_h5(const std::filesystem::path& path) const;
    static History read_h5(const std::filesystem::path& path);

private:
    std::size_t index_of(std::string_view name) const;
    std::vector<Column> columns_;
    std::map<std::string, std::size_t, std::less<>> index_;
    std::vector<double> pending_; // the row in progress, NaN where not set
    std::size_t rows_ = 0;
    std::map<std::string, std::string> attributes_;
};

} // namespace perisif::io
