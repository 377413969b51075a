#include "io/h5_file.hpp"

#include "io/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <hdf5.h>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>
#include <fmt/std.h>

namespace perisif::io {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "H5Writer stores hid_t as std::int64_t");

// HDF5 prints its error stack to stderr by default; we turn that off for the duration of a call
// and put the innermost message into the exception instead.
struct ErrorPrintingOff {
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    ErrorPrintingOff() {
        H5Eget_auto2(H5E_DEFAULT, &func, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~ErrorPrintingOff() { H5Eset_auto2(H5E_DEFAULT, func, data); }
    ErrorPrintingOff(const ErrorPrintingOff&) = delete;
    ErrorPrintingOff& operator=(const ErrorPrintingOff&) = delete;
};

std::string last_h5_error() {
    struct Collected {
        std::string api;
        std::string innermost;
    } c;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_DOWNWARD,
        [](unsigned n, const H5E_error2_t* e, void* p) -> herr_t {
            auto& c = *static_cast<Collected*>(p);
            if (n == 0 && e->func_name) c.api = e->func_name;
            if (e->desc) c.innermost = e->desc;
            return 0;
        },
        &c);
    H5Eclear2(H5E_DEFAULT);
    if (c.api.empty() && c.innermost.empty()) return "HDF5 error";
    return fmt::format("{}: {}", c.api, c.innermost);
}

[[noreturn]] void fail(const std::filesystem::path& file, std::string_view what) {
    throw std::runtime_error(fmt::format("HDF5 file {}: {}: {}", file, what, last_h5_error()));
}

// Owns one HDF5 identifier; the close function depends on the kind of object.
class Hid {
public:
    Hid(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    ~Hid() {
        if (id_ >= 0) close_(id_);
    }
    Hid(Hid&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
    Hid(const Hid&) = delete;
    Hid& operator=(const Hid&) = delete;
    Hid& operator=(Hid&&) = delete;
    operator hid_t() const { return id_; }
    bool ok() const { return id_ >= 0; }

private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

Hid checked(hid_t id, herr_t (*close)(hid_t), const std::filesystem::path& file,
            std::string_view what) {
    if (id < 0) fail(file, what);
    return Hid(id, close);
}

void check(herr_t status, const std::filesystem::path& file, std::string_view what) {
    if (status < 0) fail(file, what);
}

template <class T>
struct H5Types;
template <>
struct H5Types<double> {
    static hid_t file() { return H5T_IEEE_F64LE; }
    static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct H5Types<std::uint8_t> {
    static hid_t file() { return H5T_STD_U8LE; }
    static hid_t memory() { return H5T_NATIVE_UINT8; }
};
template <>
struct H5Types<std::int64_t> {
    static hid_t file() { return H5T_STD_I64LE; }
    static hid_t memory() { return H5T_NATIVE_INT64; }
};

Hid utf8_string_type(const std::filesystem::path& file) {
    Hid type = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "string type");
    check(H5Tset_size(type, H5T_VARIABLE), file, "string type");
    check(H5Tset_cset(type, H5T_CSET_UTF8), file, "string type");
    return type;
}

std::string name_str(std::string_view name) {
    return std::string(name);
}

// Fixed-capacity dims: rank is at most H5S_MAX_RANK (32), and std::vector here trips a bogus
// GCC 12 -Wfree-nonheap-object warning.
using Dims = std::array<hsize_t, H5S_MAX_RANK>;

// Chunks of about 1 MiB along the first dimension: big enough for deflate to pay off, small
// enough that reading one column of a history does not inflate the whole file.
Dims chunk_dims(const Dims& dims, std::size_t rank, std::size_t elem_size) {
    constexpr std::size_t target_bytes = 1u << 20;
    Dims chunk{};
    std::size_t inner = 1;
    for (std::size_t i = 1; i < rank; ++i) {
        chunk[i] = std::max<hsize_t>(dims[i], 1);
        inner *= chunk[i];
    }
    const std::size_t rows = std::max<std::size_t>(1, target_bytes / (inner * elem_size));
    chunk[0] = std::clamp<hsize_t>(dims[0], 1, rows);
    return chunk;
}

} // namespace

// ---------------------------------------------------------------------------------------------
H5Writer::H5Writer(std::filesystem::path path) : path_(std::move(path)), tmp_(tmp_path_for(path_)) {
    ErrorPrintingOff quiet;
    file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0)
        throw std::runtime_error(
            fmt::format("cannot write {}: cannot create {}: {}", path_, tmp_, last_h5_error()));
}

H5Writer::~H5Writer() {
    if (committed_) return;
    ErrorPrintingOff quiet;
    if (file_ >= 0) H5Fclose(file_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
}

void H5Writer::commit() {
    if (committed_) throw std::logic_error(fmt::format("H5Writer {}: committed twice", path_));
    ErrorPrintingOff quiet;
    const herr_t status = H5Fclose(file_);
    file_ = -1;
    if (status < 0) {
        std::error_code ec;
        std::filesystem::remove(tmp_, ec);
        committed_ = true; // nothing left to clean up
        fail(path_, "close");
    }
    committed_ = true;
    commit_tmp_file(tmp_, path_);
}

template <class T>
void H5Writer::write_dataset_impl(std::string_view name, const std::vector<T>& data,
                                  H5Shape shape) {
    if (committed_) throw std::logic_error(fmt::format("H5Writer {}: write after commit", path_));
    if (name.empty()) throw std::invalid_argument("H5Writer: empty dataset name");
    if (shape.empty()) shape = {data.size()};
    const std::size_t count =
        std::accumulate(shape.begin(), shape.end(), std::size_t{1}, std::multiplies<>());
    if (count != data.size())
        throw std::invalid_argument(fmt::format("H5Writer {}: dataset {} has {} values but its "
                                                "shape holds {}",
                                                path_, name, data.size(), count));
    if (shape.size() > H5S_MAX_RANK)
        throw std::invalid_argument(fmt::format("H5Writer {}: dataset {} has rank {} > {}", path_,
                                                name, shape.size(), H5S_MAX_RANK));
    ErrorPrintingOff quiet;
    const auto what = fmt::format("dataset {}", name);
    const int rank = static_cast<int>(shape.size());
    Dims dims{};
    std::copy(shape.begin(), shape.end(), dims.begin());
    // Unlimited maximum dimensions: required for zero-length chunked datasets, and lets a
    // later appender extend the file.
    Dims maxdims{};
    maxdims.fill(H5S_UNLIMITED);
    Hid space = checked(H5Screate_simple(rank, dims.data(), maxdims.data()), H5Sclose, path_, what);
    Hid dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, path_, what);
    const Dims chunk = chunk_dims(dims, shape.size(), sizeof(T));
    check(H5Pset_chunk(dcpl, rank, chunk.data()), path_, what);
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
        check(H5Pset_shuffle(dcpl), path_, what); // byte shuffle: doubles compress far better
        check(H5Pset_deflate(dcpl, 4), path_, what);
    }
    Hid lcpl = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, path_, what);
    check(H5Pset_create_intermediate_group(lcpl, 1), path_, what);
    Hid dset = checked(H5Dcreate2(file_, name_str(name).c_str(), H5Types<T>::file(), space, lcpl,
                                  dcpl, H5P_DEFAULT),
                       H5Dclose, path_, what);
    if (!data.empty())
        check(H5Dwrite(dset, H5Types<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
              path_, what);
}

void H5Writer::write_dataset(std::string_view name, const std::vector<double>& data,
                             H5Shape shape) {
    write_dataset_impl(name, data, std::move(shape));
}
void H5Writer::write_dataset(std::string_view name, const std::vector<std::uint8_t>& data,
                             H5Shape shape) {
    write_dataset_impl(name, data, std::move(shape));
}
void H5Writer::write_dataset(std::string_view name, const std::vector<std::int64_t>& data,
                             H5Shape shape) {
    write_dataset_impl(name, data, std::move(shape));
}

void H5Writer::create_group(std::string_view name) {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("group {}", name);
    Hid lcpl = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, path_, what);
    check(H5Pset_create_intermediate_group(lcpl, 1), path_, what);
    Hid group = checked(H5Gcreate2(file_, name_str(name).c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT),
                        H5Gclose, path_, what);
}

// Creates (replacing any existing one) the attribute and hands it to `write`.
template <class Fn>
void H5Writer::write_attribute_impl(std::string_view object, std::string_view key, Fn&& write) {
    if (committed_) throw std::logic_error(fmt::format("H5Writer {}: write after commit", path_));
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attribute {} of {}", key, object);
    Hid obj = checked(H5Oopen(file_, name_str(object).c_str(), H5P_DEFAULT), H5Oclose, path_, what);
    const std::string k(key);
    if (H5Aexists(obj, k.c_str()) > 0) check(H5Adelete(obj, k.c_str()), path_, what);
    write(static_cast<hid_t>(obj), k, what);
}

void H5Writer::write_attribute(std::string_view object, std::string_view key,
                               std::string_view value) {
    write_attribute_impl(
        object, key, [&](hid_t obj, const std::string& k, const std::string& what) {
            Hid type = utf8_string_type(path_);
            Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, path_, what);
            Hid attr = checked(H5Acreate2(obj, k.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                               H5Aclose, path_, what);
            const std::string v(value);
            const char* p = v.c_str();
            check(H5Awrite(attr, type, &p), path_, what);
        });
}

void H5Writer::write_attribute(std::string_view object, std::string_view key,
                               const std::vector<std::string>& values) {
    write_attribute_impl(
        object, key, [&](hid_t obj, const std::string& k, const std::string& what) {
            Hid type = utf8_string_type(path_);
            const hsize_t n = values.size();
            Hid space = checked(H5Screate_simple(1, &n, nullptr), H5Sclose, path_, what);
            Hid attr = checked(H5Acreate2(obj, k.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                               H5Aclose, path_, what);
            std::vector<const char*> ptrs;
            for (const auto& s : values)
                ptrs.push_back(s.c_str());
            if (!ptrs.empty()) check(H5Awrite(attr, type, ptrs.data()), path_, what);
        });
}

void H5Writer::write_attribute(std::string_view object, std::string_view key, double value) {
    write_attribute_impl(
        object, key, [&](hid_t obj, const std::string& k, const std::string& what) {
            Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, path_, what);
            Hid attr =
                checked(H5Acreate2(obj, k.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                        H5Aclose, path_, what);
            check(H5Awrite(attr, H5T_NATIVE_DOUBLE, &value), path_, what);
        });
}

void H5Writer::write_attribute(std::string_view object, std::string_view key, std::int64_t value) {
    write_attribute_impl(
        object, key, [&](hid_t obj, const std::string& k, const std::string& what) {
            Hid space = checked(H5Screate(H5S_SCALAR), H5Sclose, path_, what);
            Hid attr =
                checked(H5Acreate2(obj, k.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                        H5Aclose, path_, what);
            check(H5Awrite(attr, H5T_NATIVE_INT64, &value), path_, what);
        });
}

// ---------------------------------------------------------------------------------------------
namespace {

// One attribute opened for reading, with its type and dataspace.
struct OpenAttribute {
    Hid obj;
    Hid attr;
    Hid type;
    Hid space;
    hssize_t count() const { return H5Sget_simple_extent_npoints(space); }
};

OpenAttribute open_attribute(hid_t file, const std::filesystem::path& path, std::string_view object,
                             std::string_view key, const std::string& what) {
    Hid obj = checked(H5Oopen(file, name_str(object).c_str(), H5P_DEFAULT), H5Oclose, path, what);
    Hid attr = checked(H5Aopen(obj, name_str(key).c_str(), H5P_DEFAULT), H5Aclose, path, what);
    Hid type = checked(H5Aget_type(attr), H5Tclose, path, what);
    Hid space = checked(H5Aget_space(attr), H5Sclose, path, what);
    return OpenAttribute{std::move(obj), std::move(attr), std::move(type), std::move(space)};
}

// Reads a string attribute of any element count, variable- or fixed-length.
std::vector<std::string> read_strings(OpenAttribute& a, const std::filesystem::path& path,
                                      const std::string& what) {
    if (H5Tget_class(a.type) != H5T_STRING)
        throw std::runtime_error(fmt::format("HDF5 file {}: {} is not a string", path, what));
    const auto n = static_cast<std::size_t>(a.count());
    std::vector<std::string> out;
    out.reserve(n);
    if (H5Tis_variable_str(a.type) > 0) {
        Hid mem = utf8_string_type(path);
        std::vector<char*> ptrs(n, nullptr);
        if (n > 0) check(H5Aread(a.attr, mem, ptrs.data()), path, what);
        for (char* p : ptrs) {
            out.emplace_back(p ? p : "");
            H5free_memory(p);
        }
        return out;
    }
    const std::size_t size = H5Tget_size(a.type);
    std::vector<char> buf(n * size + 1, '\0');
    Hid mem = checked(H5Tcopy(a.type), H5Tclose, path, what);
    if (n > 0) check(H5Aread(a.attr, mem, buf.data()), path, what);
    const bool space_padded = H5Tget_strpad(a.type) == H5T_STR_SPACEPAD;
    for (std::size_t i = 0; i < n; ++i) {
        std::string s(buf.data() + i * size, size);
        if (const auto nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
        if (space_padded) s.erase(s.find_last_not_of(' ') + 1);
        out.push_back(std::move(s));
    }
    return out;
}

template <class T>
void check_stored_type(hid_t type, const std::filesystem::path& path, std::string_view name) {
    const H5T_class_t cls = H5Tget_class(type);
    bool ok;
    if constexpr (std::is_floating_point_v<T>) {
        ok = cls == H5T_FLOAT;
    } else {
        const H5T_sign_t want = std::is_signed_v<T> ? H5T_SGN_2 : H5T_SGN_NONE;
        ok = cls == H5T_INTEGER && H5Tget_size(type) == sizeof(T) && H5Tget_sign(type) == want;
    }
    if (!ok)
        throw std::runtime_error(fmt::format("HDF5 file {}: dataset {} does not hold {}", path,
                                             name,
                                             std::is_floating_point_v<T> ? "floating-point values"
                                             : std::is_signed_v<T>       ? "64-bit signed integers"
                                                                   : "8-bit unsigned integers"));
}

} // namespace

H5Reader::H5Reader(std::filesystem::path path) : path_(std::move(path)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path_, ec))
        throw std::runtime_error(fmt::format("cannot read {}: no such file", path_));
    ErrorPrintingOff quiet;
    file_ = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file_ < 0)
        throw std::runtime_error(
            fmt::format("cannot read {}: not an HDF5 file? {}", path_, last_h5_error()));
}

H5Reader::~H5Reader() {
    ErrorPrintingOff quiet;
    if (file_ >= 0) H5Fclose(file_);
}

bool H5Reader::has(std::string_view name) const {
    ErrorPrintingOff quiet;
    // H5Lexists fails (rather than answering no) when an intermediate group is missing, so
    // walk the path one component at a time.
    std::string prefix;
    std::size_t start = 0;
    while (start < name.size()) {
        std::size_t end = name.find('/', start);
        if (end == std::string_view::npos) end = name.size();
        if (end > start) {
            if (!prefix.empty() && prefix.back() != '/') prefix += '/';
            prefix.append(name.substr(start, end - start));
            if (H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) {
                H5Eclear2(H5E_DEFAULT);
                return false;
            }
        }
        start = end + 1;
    }
    return true;
}

bool H5Reader::has_attribute(std::string_view object, std::string_view key) const {
    if (!has(object)) return false;
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attribute {} of {}", key, object);
    Hid obj = checked(H5Oopen(file_, name_str(object).c_str(), H5P_DEFAULT), H5Oclose, path_, what);
    return H5Aexists(obj, name_str(key).c_str()) > 0;
}

H5Shape H5Reader::shape(std::string_view name) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("dataset {}", name);
    Hid dset = checked(H5Dopen2(file_, name_str(name).c_str(), H5P_DEFAULT), H5Dclose, path_, what);
    Hid space = checked(H5Dget_space(dset), H5Sclose, path_, what);
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank < 0) fail(path_, what);
    Dims dims{};
    if (rank > 0) check(H5Sget_simple_extent_dims(space, dims.data(), nullptr), path_, what);
    return H5Shape(dims.begin(), dims.begin() + rank);
}

template <class T>
std::vector<T> H5Reader::read_dataset(std::string_view name) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("dataset {}", name);
    Hid dset = checked(H5Dopen2(file_, name_str(name).c_str(), H5P_DEFAULT), H5Dclose, path_, what);
    Hid type = checked(H5Dget_type(dset), H5Tclose, path_, what);
    check_stored_type<T>(type, path_, name);
    Hid space = checked(H5Dget_space(dset), H5Sclose, path_, what);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n < 0) fail(path_, what);
    std::vector<T> out(static_cast<std::size_t>(n));
    if (n > 0)
        check(H5Dread(dset, H5Types<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path_,
              what);
    return out;
}

template std::vector<double> H5Reader::read_dataset<double>(std::string_view) const;
template std::vector<std::uint8_t> H5Reader::read_dataset<std::uint8_t>(std::string_view) const;
template std::vector<std::int64_t> H5Reader::read_dataset<std::int64_t>(std::string_view) const;

std::string H5Reader::read_string_attribute(std::string_view object, std::string_view key) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attribute {} of {}", key, object);
    auto a = open_attribute(file_, path_, object, key, what);
    auto values = read_strings(a, path_, what);
    if (values.size() != 1)
        throw std::runtime_error(
            fmt::format("HDF5 file {}: {} holds {} strings, not one", path_, what, values.size()));
    return std::move(values.front());
}

std::vector<std::string> H5Reader::read_strings_attribute(std::string_view object,
                                                          std::string_view key) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attribute {} of {}", key, object);
    auto a = open_attribute(file_, path_, object, key, what);
    return read_strings(a, path_, what);
}

double H5Reader::read_double_attribute(std::string_view object, std::string_view key) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attribute {} of {}", key, object);
    auto a = open_attribute(file_, path_, object, key, what);
    const H5T_class_t cls = H5Tget_class(a.type);
    if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || a.count() != 1)
        throw std::runtime_error(fmt::format("HDF5 file {}: {} is not one number", path_, what));
    double v = 0;
    check(H5Aread(a.attr, H5T_NATIVE_DOUBLE, &v), path_, what);
    return v;
}

std::int64_t H5Reader::read_int_attribute(std::string_view object, std::string_view key) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attribute {} of {}", key, object);
    auto a = open_attribute(file_, path_, object, key, what);
    if (H5Tget_class(a.type) != H5T_INTEGER || a.count() != 1)
        throw std::runtime_error(fmt::format("HDF5 file {}: {} is not one integer", path_, what));
    std::int64_t v = 0;
    check(H5Aread(a.attr, H5T_NATIVE_INT64, &v), path_, what);
    return v;
}

std::vector<std::string> H5Reader::attribute_names(std::string_view object) const {
    ErrorPrintingOff quiet;
    const auto what = fmt::format("attributes of {}", object);
    Hid obj = checked(H5Oopen(file_, name_str(object).c_str(), H5P_DEFAULT), H5Oclose, path_, what);
    std::vector<std::string> names;
    hsize_t idx = 0;
    check(H5Aiterate2(
              obj, H5_INDEX_NAME, H5_ITER_INC, &idx,
              [](hid_t, const char* name, const H5A_info_t*, void* p) -> herr_t {
                  static_cast<std::vector<std::string>*>(p)->emplace_back(name);
                  return 0;
              },
              &names),
          path_, what);
    return names;
}

} // namespace perisif::io
