#include "io/history.hpp"

#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/std.h>

namespace perisif::io {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view group = "history";

void validate_name(std::string_view name) {
    const auto bad = [&](std::string_view why) {
        throw std::invalid_argument(fmt::format("history column name '{}': {}", name, why));
    };
    if (name.empty()) bad("empty");
    std::size_t start = 0;
    while (true) {
        const std::size_t end = std::min(name.find('/', start), name.size());
        const auto part = name.substr(start, end - start);
        if (part.empty()) bad("empty component (leading, trailing or double '/')");
        if (part == "." || part == "..") bad("'.' and '..' are not allowed as components");
        if (end == name.size()) break;
        start = end + 1;
    }
}

bool is_group_of(std::string_view group_name, std::string_view name) {
    return name.size() > group_name.size() && name.starts_with(group_name) &&
           name[group_name.size()] == '/';
}

std::string dataset_name(std::string_view column) {
    return fmt::format("{}/{}", group, column);
}

} // namespace

void History::add_column(std::string name, std::string unit) {
    validate_name(name);
    for (const auto& c : columns_) {
        if (c.name == name)
            throw std::invalid_argument(fmt::format("history column '{}' added twice", name));
        if (is_group_of(c.name, name) || is_group_of(name, c.name))
            throw std::invalid_argument(fmt::format(
                "history columns '{}' and '{}': a name cannot be both a column and a group", c.name,
                name));
    }
    index_.emplace(name, columns_.size());
    columns_.push_back(Column{std::move(name), std::move(unit), std::vector<double>(rows_, nan)});
    pending_.push_back(nan);
}

bool History::has_column(std::string_view name) const {
    return index_.contains(name);
}

std::size_t History::index_of(std::string_view name) const {
    const auto it = index_.find(name);
    if (it == index_.end())
        throw std::out_of_range(fmt::format("history has no column '{}'", name));
    return it->second;
}

void History::set(std::string_view name, double value) {
    const auto it = index_.find(name);
    if (it == index_.end())
        throw std::invalid_argument(fmt::format("history has no column '{}'", name));
    pending_[it->second] = value;
}

void History::end_row() {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
        columns_[i].values.push_back(pending_[i]);
        pending_[i] = nan;
    }
    ++rows_;
}

const std::vector<double>& History::column(std::string_view name) const {
    return columns_[index_of(name)].values;
}

const std::string& History::unit(std::string_view name) const {
    return columns_[index_of(name)].unit;
}

void History::set_attribute(std::string key, std::string value) {
    if (key.empty()) throw std::invalid_argument("history attribute with an empty key");
    attributes_.insert_or_assign(std::move(key), std::move(value));
}

void History::write_h5(const std::filesystem::path& path) const {
    H5Writer out(path);
    out.create_group(group);
    std::vector<std::string> names;
    for (const auto& c : columns_)
        names.push_back(c.name);
    out.write_attribute(group, "columns", names); // HDF5 lists links by name, not by insertion
    out.write_attribute(group, "format", "perisif-history");
    out.write_attribute(group, "format_version", std::int64_t{1});
    for (const auto& c : columns_) {
        const auto name = dataset_name(c.name);
        out.write_dataset(name, c.values);
        out.write_attribute(name, "unit", c.unit);
    }
    for (const auto& [key, value] : attributes_)
        out.write_attribute("/", key, value);
    out.commit();
}

History History::read_h5(const std::filesystem::path& path) {
    H5Reader in(path);
    if (!in.has(group) || !in.has_attribute(group, "columns"))
        throw std::runtime_error(fmt::format(
            "cannot read {}: not a history file (no /history group with a 'columns' attribute)",
            path));
    History h;
    bool first = true;
    for (auto& name : in.read_strings_attribute(group, "columns")) {
        const auto dset = dataset_name(name);
        std::string unit =
            in.has_attribute(dset, "unit") ? in.read_string_attribute(dset, "unit") : std::string();
        auto values = in.read_dataset<double>(dset);
        if (first) h.rows_ = values.size();
        if (values.size() != h.rows_)
            throw std::runtime_error(fmt::format("cannot read {}: column '{}' has {} rows, not {}",
                                                 path, name, values.size(), h.rows_));
        first = false;
        h.add_column(std::move(name), std::move(unit));
        h.columns_.back().values = std::move(values);
    }
    for (const auto& key : in.attribute_names("/"))
        h.attributes_.emplace(key, in.read_string_attribute("/", key));
    return h;
}

} // namespace perisif::io
