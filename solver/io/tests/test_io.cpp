// Tests of the output module: VTK frames, HDF5 histories/checkpoint files, JSON, run dirs.
#include "io/atomic_file.hpp"
#include "io/h5_file.hpp"
#include "io/history.hpp"
#include "io/json_result.hpp"
#include "io/run_dir.hpp"
#include "io/vtk_fields.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <unistd.h>

#include <gtest/gtest.h>
#include <hdf5.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace fs = std::filesystem;
using namespace perisif::io;

namespace {

// A fresh, empty scratch directory per test, under the build tree.
fs::path scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = fs::path(PERISIF_BINARY_DIR) / "test_io_scratch" /
                         (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
    std::ofstream out(p);
    out << text;
    ASSERT_TRUE(out.good()) << p;
}

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Expects `f` to throw E whose message contains `needle`.
template <class E, class F>
void expect_throw_containing(F&& f, const std::string& needle) {
    try {
        f();
        ADD_FAILURE() << "no exception; expected one mentioning " << needle;
    } catch (const E& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

FieldFrame sample_frame() {
    FieldFrame f;
    f.time = 1.25e-6;
    for (int i = 0; i < 5; ++i)
        f.points.push_back({0.1 * i, -0.2 * i + 1e-9, 3.0 + i / 7.0});
    FieldFrame::Scalar damage{"damage", {}}, volume{"volume", {}};
    FieldFrame::Vector u{"displacement", {}};
    FieldFrame::Tensor s{"stress", {}};
    for (int i = 0; i < 5; ++i) {
        damage.v.push_back(i / 4.0);
        volume.v.push_back(1e-12 * (i + 1) + 1.0 / 3.0);
        u.v.push_back({1.0 / (i + 1), -2.0 * i, std::sqrt(2.0) * i});
        // Distinct components so that any permutation is caught.
        s.v.push_back({11.0 + i, 22.0 + i, 33.0 + i, 12.0 + i, 23.0 + i, 13.0 + i});
    }
    f.scalars = {damage, volume};
    f.vectors = {u};
    f.tensors = {s};
    return f;
}

} // namespace

// ---------------------------------------------------------------------------------------------
TEST(VtkFields, FrameRoundTripsEveryValue) {
    const auto dir = scratch();
    const auto file = dir / "frame_0001.vtu";
    const FieldFrame in = sample_frame();
    write_vtu(file, in);
    EXPECT_FALSE(fs::exists(tmp_path_for(file)));

    const FieldFrame out = read_vtu(file);
    EXPECT_EQ(out.time, in.time);
    ASSERT_EQ(out.points.size(), in.points.size());
    for (std::size_t i = 0; i < in.points.size(); ++i)
        EXPECT_EQ(out.points[i], in.points[i]) << i;
    ASSERT_EQ(out.scalars.size(), 2u);
    ASSERT_EQ(out.vectors.size(), 1u);
    ASSERT_EQ(out.tensors.size(), 1u);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(out.scalars[k].name, in.scalars[k].name);
        EXPECT_EQ(out.scalars[k].v, in.scalars[k].v);
    }
    EXPECT_EQ(out.vectors[0].name, "displacement");
    EXPECT_EQ(out.vectors[0].v, in.vectors[0].v);
    EXPECT_EQ(out.tensors[0].name, "stress");
    EXPECT_EQ(out.tensors[0].v, in.tensors[0].v);
}

TEST(VtkFields, FileIsAppendedCompressedWithVertexCellsAndFullTensor) {
    const auto dir = scratch();
    const auto file = dir / "frame.vtu";
    const FieldFrame in = sample_frame();
    write_vtu(file, in);

    const std::string text = slurp(file);
    EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
    EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_NE(text.find("format=\"appended\""), std::string::npos);
    EXPECT_NE(text.find("encoding=\"raw\""), std::string::npos);
    EXPECT_NE(text.find("Name=\"TIME\""), std::string::npos);
    EXPECT_NE(text.find("Tensors=\"stress\""), std::string::npos);

    // Read with VTK directly: the 9 components must be the symmetric 3x3, row-major.
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkUnstructuredGrid* grid = reader->GetOutput();
    ASSERT_EQ(grid->GetNumberOfCells(), 5);
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
        EXPECT_EQ(grid->GetCellType(c), VTK_VERTEX);
        ASSERT_EQ(grid->GetCell(c)->GetNumberOfPoints(), 1);
        EXPECT_EQ(grid->GetCell(c)->GetPointId(0), c);
    }
    vtkDataArray* t = grid->GetPointData()->GetTensors();
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(t->GetNumberOfComponents(), 9);
    for (vtkIdType i = 0; i < 5; ++i) {
        const double d = static_cast<double>(i);
        const double expected[9] = {11 + d, 12 + d, 13 + d, 12 + d, 22 + d,
                                    23 + d, 13 + d, 23 + d, 33 + d};
        for (int k = 0; k < 9; ++k)
            EXPECT_EQ(t->GetComponent(i, k), expected[k]) << "point " << i << " component " << k;
    }
    ASSERT_NE(grid->GetFieldData()->GetArray("TimeValue"), nullptr);
    EXPECT_EQ(grid->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), in.time);
}

TEST(VtkFields, EmptyFrameRoundTrips) {
    const auto dir = scratch();
    FieldFrame in;
    in.time = 3.0;
    in.scalars.push_back({"damage", {}});
    write_vtu(dir / "empty.vtu", in);
    const auto out = read_vtu(dir / "empty.vtu");
    EXPECT_TRUE(out.points.empty());
    EXPECT_EQ(out.time, 3.0);
    ASSERT_EQ(out.scalars.size(), 1u);
    EXPECT_EQ(out.scalars[0].name, "damage");
}

TEST(VtkFields, InvalidFramesAreRejected) {
    const auto dir = scratch();
    FieldFrame f = sample_frame();
    f.scalars[0].v.pop_back();
    expect_throw_containing<std::invalid_argument>([&] { write_vtu(dir / "a.vtu", f); }, "damage");
    f = sample_frame();
    f.vectors[0].name = "damage";
    expect_throw_containing<std::invalid_argument>([&] { write_vtu(dir / "a.vtu", f); }, "twice");
    f = sample_frame();
    f.tensors[0].name.clear();
    EXPECT_THROW(write_vtu(dir / "a.vtu", f), std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir / "a.vtu"));
}

TEST(VtkFields, UnwritableAndUnreadablePathsNameThePath) {
    const auto dir = scratch();
    const auto missing = dir / "no_such_dir" / "frame.vtu";
    expect_throw_containing<std::runtime_error>([&] { write_vtu(missing, sample_frame()); },
                                                missing.string());
    expect_throw_containing<std::runtime_error>([&] { read_vtu(missing); }, missing.string());
    write_text(dir / "junk.vtu", "not xml at all");
    expect_throw_containing<std::runtime_error>([&] { read_vtu(dir / "junk.vtu"); }, "junk.vtu");
}

TEST(VtkFields, PvdIndexesFramesByTime) {
    const auto dir = scratch();
    const auto pvd = dir / "fields.pvd";
    write_pvd(pvd, {{0.0, "frames/f_0.vtu"}, {0.1, "frames/f_1.vtu"}, {2.5e-7, "a&b\".vtu"}});
    const std::string xml = slurp(pvd);
    EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0), 0u);
    EXPECT_NE(xml.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"frames/f_0.vtu\"/>"),
              std::string::npos);
    EXPECT_NE(xml.find("timestep=\"0.1\" group=\"\" part=\"0\" file=\"frames/f_1.vtu\""),
              std::string::npos);
    EXPECT_NE(xml.find("timestep=\"2.5e-07\" group=\"\" part=\"0\" file=\"a&amp;b&quot;.vtu\""),
              std::string::npos)
        << xml;
    EXPECT_NE(xml.find("</Collection>\n</VTKFile>\n"), std::string::npos);
    EXPECT_FALSE(fs::exists(tmp_path_for(pvd)));
    EXPECT_THROW(write_pvd(pvd, {{std::nan(""), "x.vtu"}}), std::invalid_argument);
    EXPECT_EQ(slurp(pvd), xml); // a rejected rewrite leaves the old index alone
}

// ---------------------------------------------------------------------------------------------
namespace {

History sample_history() {
    History h;
    h.add_column("time", "s");
    h.add_column("load", "N");
    h.add_column("J/contour0/J1", "J/m^2");
    h.add_column("J/contour0/J2", "J/m^2");
    h.add_column("J/contour1/J1", "J/m^2");
    h.set("time", 0.0);
    h.set("load", 10.0);
    h.set("J/contour0/J1", 1.5);
    h.set("J/contour0/J2", -0.25);
    h.set("J/contour1/J1", 1.4);
    h.end_row();
    h.set("time", 1e-6);
    h.set("load", 20.0);
    h.set("J/contour0/J1", 2.5); // J2 and contour1 missing in this row
    h.end_row();
    h.set("time", 2e-6);
    h.end_row();
    h.add_column("crack/length", "m"); // added late: NaN for the rows before
    h.set("time", 3e-6);
    h.set("crack/length", 0.01);
    h.end_row();
    h.set_attribute("git_commit", "abc123");
    h.set_attribute("scene", "mode_I_plate.toml");
    return h;
}

} // namespace

TEST(History, MissingValuesAreNaN) {
    const History h = sample_history();
    EXPECT_EQ(h.rows(), 4u);
    const auto& j2 = h.column("J/contour0/J2");
    ASSERT_EQ(j2.size(), 4u);
    EXPECT_EQ(j2[0], -0.25);
    EXPECT_TRUE(std::isnan(j2[1]));
    EXPECT_TRUE(std::isnan(j2[2]));
    EXPECT_TRUE(std::isnan(j2[3]));
    const auto& crack = h.column("crack/length");
    ASSERT_EQ(crack.size(), 4u);
    EXPECT_TRUE(std::isnan(crack[0]) && std::isnan(crack[1]) && std::isnan(crack[2]));
    EXPECT_EQ(crack[3], 0.01);
    EXPECT_EQ(h.unit("load"), "N");
}

TEST(History, RoundTripsThroughHdf5) {
    const auto dir = scratch();
    const auto file = dir / "history.h5";
    const History in = sample_history();
    in.write_h5(file);
    EXPECT_FALSE(fs::exists(tmp_path_for(file)));

    const History out = History::read_h5(file);
    EXPECT_EQ(out.rows(), in.rows());
    ASSERT_EQ(out.columns().size(), in.columns().size());
    for (std::size_t c = 0; c < in.columns().size(); ++c) {
        const auto& a = in.columns()[c];
        const auto& b = out.columns()[c];
        EXPECT_EQ(b.name, a.name); // insertion order, not HDF5's alphabetical order
        EXPECT_EQ(b.unit, a.unit);
        ASSERT_EQ(b.values.size(), a.values.size());
        for (std::size_t r = 0; r < a.values.size(); ++r) {
            if (std::isnan(a.values[r]))
                EXPECT_TRUE(std::isnan(b.values[r])) << a.name << " row " << r;
            else
                EXPECT_EQ(b.values[r], a.values[r]) << a.name << " row " << r;
        }
    }
    EXPECT_EQ(out.attributes(), in.attributes());
}

TEST(History, LayoutIsNestedChunkedAndCompressed) {
    const auto dir = scratch();
    const auto file = dir / "history.h5";
    sample_history().write_h5(file);

    H5Reader r(file);
    EXPECT_TRUE(r.has("history/J/contour0/J1"));
    EXPECT_TRUE(r.has("history/J/contour1"));
    EXPECT_FALSE(r.has("history/J/contour2/J1"));
    EXPECT_EQ(r.read_string_attribute("history/J/contour0/J1", "unit"), "J/m^2");
    EXPECT_EQ(r.read_string_attribute("history/time", "unit"), "s");
    EXPECT_EQ(r.read_string_attribute("/", "git_commit"), "abc123");
    EXPECT_EQ(r.read_string_attribute("history", "format"), "perisif-history");
    EXPECT_EQ(r.read_int_attribute("history", "format_version"), 1);
    EXPECT_EQ(r.shape("history/load"), (H5Shape{4}));

    // Check the storage with the C API directly.
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t d = H5Dopen2(f, "/history/J/contour0/J1", H5P_DEFAULT);
    ASSERT_GE(d, 0);
    const hid_t dcpl = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
    bool deflate = false;
    for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
        unsigned flags = 0;
        size_t nelem = 0;
        unsigned config = 0;
        if (H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &nelem, nullptr, 0, nullptr,
                           &config) == H5Z_FILTER_DEFLATE)
            deflate = true;
    }
    EXPECT_TRUE(deflate);
    const hid_t type = H5Dget_type(d);
    EXPECT_EQ(H5Tget_class(type), H5T_FLOAT);
    EXPECT_EQ(H5Tget_size(type), 8u);
    H5Tclose(type);
    H5Pclose(dcpl);
    H5Dclose(d);
    H5Fclose(f);
}

TEST(History, EmptyAndRowInProgress) {
    const auto dir = scratch();
    History h;
    h.add_column("time", "s");
    h.write_h5(dir / "empty.h5");
    const History e = History::read_h5(dir / "empty.h5");
    EXPECT_EQ(e.rows(), 0u);
    ASSERT_EQ(e.columns().size(), 1u);
    EXPECT_TRUE(e.column("time").empty());

    h.set("time", 1.0);
    h.end_row();
    h.set("time", 2.0); // not ended: not written
    h.write_h5(dir / "one.h5");
    EXPECT_EQ(History::read_h5(dir / "one.h5").column("time"), std::vector<double>{1.0});
}

TEST(History, RejectsBadNamesAndUnknownColumns) {
    History h;
    h.add_column("J/contour0/J1", "J/m^2");
    EXPECT_THROW(h.add_column("J/contour0/J1", "x"), std::invalid_argument);
    EXPECT_THROW(h.add_column("J/contour0", "x"), std::invalid_argument); // is a group
    EXPECT_THROW(h.add_column("J/contour0/J1/x", "x"), std::invalid_argument);
    for (const char* bad : {"", "/a", "a/", "a//b", "a/./b", "..", "a/.."})
        EXPECT_THROW(h.add_column(bad, ""), std::invalid_argument) << bad;
    h.add_column("J/contour0/J10", "J/m^2"); // a common prefix is not a group
    EXPECT_THROW(h.set("nope", 1.0), std::invalid_argument);
    EXPECT_THROW(h.column("nope"), std::out_of_range);
    EXPECT_TRUE(h.has_column("J/contour0/J10"));
}

TEST(History, FailedOrAbandonedWritesKeepThePreviousFile) {
    const auto dir = scratch();
    const auto file = dir / "history.h5";
    sample_history().write_h5(file);
    const std::string before = slurp(file);
    {
        H5Writer w(file); // abandoned without commit(): e.g. the run died mid-write
        w.write_dataset("history/time", std::vector<double>{42.0});
        EXPECT_TRUE(fs::exists(tmp_path_for(file)));
    }
    EXPECT_FALSE(fs::exists(tmp_path_for(file)));
    EXPECT_EQ(slurp(file), before);

    const auto missing = dir / "nope" / "history.h5";
    expect_throw_containing<std::runtime_error>([&] { sample_history().write_h5(missing); },
                                                missing.string());
}

TEST(History, ReadingSomethingElseFails) {
    const auto dir = scratch();
    write_text(dir / "text.h5", "hello");
    expect_throw_containing<std::runtime_error>([&] { History::read_h5(dir / "text.h5"); },
                                                "text.h5");
    {
        H5Writer w(dir / "other.h5");
        w.write_dataset("positions", std::vector<double>{1, 2, 3});
        w.commit();
    }
    expect_throw_containing<std::runtime_error>([&] { History::read_h5(dir / "other.h5"); },
                                                "not a history file");
    EXPECT_THROW(History::read_h5(dir / "absent.h5"), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
TEST(H5File, CheckpointStyleDatasetsRoundTrip) {
    const auto dir = scratch();
    const auto file = dir / "checkpoint.h5";
    std::vector<double> positions(12);
    for (std::size_t i = 0; i < positions.size(); ++i)
        positions[i] = 0.5 * static_cast<double>(i) - 1.0 / 3.0;
    std::vector<std::uint8_t> broken(256);
    for (std::size_t i = 0; i < broken.size(); ++i)
        broken[i] = static_cast<std::uint8_t>(255 - i);
    const std::vector<std::int64_t> ids{-5, 0, std::numeric_limits<std::int64_t>::max()};
    std::vector<double> big(300000); // several chunks
    for (std::size_t i = 0; i < big.size(); ++i)
        big[i] = std::sin(0.001 * static_cast<double>(i));
    {
        H5Writer w(file);
        w.write_dataset("state/positions", positions, {4, 3});
        w.write_dataset("state/bonds/broken", broken);
        w.write_dataset("ids", ids);
        w.write_dataset("big", big);
        w.write_dataset("none", std::vector<double>{});
        w.write_attribute("/", "step", std::int64_t{1200});
        w.write_attribute("/", "time", 2.5e-5);
        w.write_attribute("/", "scene", "plate.toml");
        w.write_attribute("state", "names", std::vector<std::string>{"x", "y", "z"});
        w.write_attribute("/", "scene", "plate2.toml"); // rewriting replaces
        EXPECT_FALSE(fs::exists(file));                 // nothing at the final path before commit
        w.commit();
        EXPECT_THROW(w.commit(), std::logic_error);
    }
    H5Reader r(file);
    EXPECT_EQ(r.shape("state/positions"), (H5Shape{4, 3}));
    EXPECT_EQ(r.read_dataset<double>("state/positions"), positions);
    EXPECT_EQ(r.read_dataset<std::uint8_t>("state/bonds/broken"), broken);
    EXPECT_EQ(r.read_dataset<std::int64_t>("ids"), ids);
    EXPECT_EQ(r.read_dataset<double>("big"), big);
    EXPECT_TRUE(r.read_dataset<double>("none").empty());
    EXPECT_EQ(r.read_int_attribute("/", "step"), 1200);
    EXPECT_EQ(r.read_double_attribute("/", "time"), 2.5e-5);
    EXPECT_EQ(r.read_string_attribute("/", "scene"), "plate2.toml");
    EXPECT_EQ(r.read_strings_attribute("state", "names"),
              (std::vector<std::string>{"x", "y", "z"}));
    EXPECT_EQ(r.attribute_names("/"), (std::vector<std::string>{"scene", "step", "time"}));
    EXPECT_TRUE(r.has_attribute("/", "step"));
    EXPECT_FALSE(r.has_attribute("/", "nope"));
    EXPECT_FALSE(r.has_attribute("missing/group", "nope"));
    EXPECT_FALSE(r.has("state/velocities"));
    EXPECT_FALSE(r.has("a/b/c"));
    EXPECT_TRUE(fs::file_size(file) < big.size() * sizeof(double)); // deflate did something
}

TEST(H5File, TypeAndShapeMismatchesAreErrors) {
    const auto dir = scratch();
    const auto file = dir / "c.h5";
    {
        H5Writer w(file);
        EXPECT_THROW(w.write_dataset("x", std::vector<double>(5), {2, 3}), std::invalid_argument);
        w.write_dataset("flags", std::vector<std::uint8_t>{1, 0, 1});
        w.write_dataset("x", std::vector<double>{1.0});
        expect_throw_containing<std::runtime_error>(
            [&] { w.write_dataset("x", std::vector<double>{2.0}); }, "dataset x");
        expect_throw_containing<std::runtime_error>([&] { w.write_attribute("missing", "k", 1.0); },
                                                    "missing");
        w.commit();
    }
    H5Reader r(file);
    expect_throw_containing<std::runtime_error>([&] { r.read_dataset<double>("flags"); },
                                                "floating-point");
    expect_throw_containing<std::runtime_error>([&] { r.read_dataset<std::uint8_t>("x"); },
                                                "8-bit unsigned");
    expect_throw_containing<std::runtime_error>([&] { r.read_dataset<std::int64_t>("flags"); },
                                                "64-bit signed");
    expect_throw_containing<std::runtime_error>([&] { r.read_dataset<double>("nope"); }, "nope");
}

// ---------------------------------------------------------------------------------------------
TEST(Json, AtomicWriteRoundTripsAndReplaces) {
    const auto dir = scratch();
    const auto file = dir / "result.json";
    nlohmann::json j = {{"status", "ok"}, {"K_I", 1.234567890123}, {"nan", std::nan("")}};
    write_json_atomic(file, j);
    EXPECT_FALSE(fs::exists(tmp_path_for(file)));
    const auto back = read_json(file);
    EXPECT_EQ(back["status"], "ok");
    EXPECT_EQ(back["K_I"].get<double>(), 1.234567890123);
    EXPECT_TRUE(back["nan"].is_null());
    EXPECT_EQ(slurp(file).back(), '\n');

    write_json_atomic(file, {{"status", "second"}});
    EXPECT_EQ(read_json(file)["status"], "second");
}

TEST(Json, FailedWriteLeavesOldFileAndNamesPath) {
    const auto dir = scratch();
    const auto file = dir / "result.json";
    write_json_atomic(file, {{"status", "old"}});
    fs::create_directory(tmp_path_for(file)); // the tmp file cannot be created
    expect_throw_containing<std::runtime_error>(
        [&] {
            write_json_atomic(file, {{"status", "new"}});
        },
        file.string());
    EXPECT_EQ(read_json(file)["status"], "old");
    fs::remove(tmp_path_for(file));

    const auto missing = dir / "no" / "result.json";
    expect_throw_containing<std::runtime_error>([&] { write_json_atomic(missing, {}); },
                                                missing.string());
    expect_throw_containing<std::runtime_error>([&] { read_json(missing); }, missing.string());
    write_text(dir / "bad.json", "{\"a\": ");
    expect_throw_containing<std::runtime_error>([&] { read_json(dir / "bad.json"); }, "bad.json");
}

TEST(Json, ProvenanceIsCollectedAndSerialised) {
    const auto p = Provenance::collect(8, {"abc123-dirty", "0123456789abcdef", "Release", "GNU 12.2.0"});
    EXPECT_EQ(p.threads, 8);
    EXPECT_EQ(p.git_commit, "abc123-dirty");
    EXPECT_EQ(p.results_fingerprint, "0123456789abcdef");
    EXPECT_EQ(p.build_type, "Release");
    EXPECT_EQ(p.compiler, "GNU 12.2.0");
    EXPECT_FALSE(p.hostname.empty());
    EXPECT_FALSE(p.cpu_model.empty());
    EXPECT_TRUE(std::regex_match(p.date_utc,
                                 std::regex(R"(20\d\d-[01]\d-[0-3]\dT[0-2]\d:[0-5]\d:[0-6]\dZ)")))
        << p.date_utc;
    const nlohmann::json j = p;
    EXPECT_EQ(j.at("cpu_model"), p.cpu_model);
    EXPECT_EQ(j.at("threads"), 8);
    EXPECT_EQ(j.size(), 8u);
    const auto q = j.get<Provenance>();
    EXPECT_EQ(q.hostname, p.hostname);
    EXPECT_EQ(q.date_utc, p.date_utc);
    EXPECT_EQ(q.threads, p.threads);
    EXPECT_EQ(q.results_fingerprint, p.results_fingerprint);
    // On Linux the model comes from /proc/cpuinfo when it has one.
    if (slurp("/proc/cpuinfo").find("model name") != std::string::npos) {
        EXPECT_NE(p.cpu_model, "unknown");
    }
}

// ---------------------------------------------------------------------------------------------
namespace {

fs::path partial_of(const fs::path& dir) {
    return fs::path(dir.string() + ".partial-" + std::to_string(::getpid()));
}

void write_result(const fs::path& file, const std::string& status) {
    write_json_atomic(file, {{"status", status}});
}

std::string status_in(const fs::path& dir) {
    return read_json(dir / "result.json").at("status").get<std::string>();
}

} // namespace

TEST(RunDirectory, CommitRenamesPartialToTarget) {
    const auto base = scratch();
    const auto dir = base / "run";
    {
        RunDirectory rd(dir);
        EXPECT_EQ(rd.target(), dir);
        EXPECT_EQ(rd.path(), partial_of(dir));
        EXPECT_TRUE(fs::is_directory(rd.path()));
        EXPECT_FALSE(fs::exists(dir));
        write_result(rd.file("result.json"), "ok");
        write_text(rd.file("history.h5"), "x");
        rd.commit();
        EXPECT_TRUE(rd.committed());
        EXPECT_THROW(rd.commit(), std::logic_error);
    }
    EXPECT_EQ(status_in(dir), "ok");
    EXPECT_TRUE(fs::exists(dir / "history.h5"));
    EXPECT_EQ(entries(base), std::vector<std::string>{"run"});
}

TEST(RunDirectory, CommitNeedsResultJson) {
    const auto base = scratch();
    RunDirectory rd(base / "run");
    EXPECT_THROW(rd.commit(), std::logic_error);
    EXPECT_THROW(rd.commit_failed(), std::logic_error);
    EXPECT_FALSE(fs::exists(base / "run"));
}

TEST(RunDirectory, DestructorRemovesPartialUnlessKept) {
    const auto base = scratch();
    {
        RunDirectory rd(base / "run");
        write_text(rd.file("frame.vtu"), "half");
    }
    EXPECT_TRUE(entries(base).empty());
    fs::path kept;
    {
        RunDirectory rd(base / "run");
        rd.keep_partial();
        kept = rd.path();
    }
    EXPECT_TRUE(fs::is_directory(kept));
    EXPECT_FALSE(fs::exists(base / "run"));
}

TEST(RunDirectory, CompletedRunIsNotOverwrittenWithoutForce) {
    const auto base = scratch();
    const auto dir = base / "run";
    fs::create_directory(dir);
    write_result(dir / "result.json", "old");
    expect_throw_containing<RunDirError>([&] { RunDirectory rd(dir); }, "--force");
    expect_throw_containing<RunDirError>([&] { RunDirectory rd(base / "run/"); }, "--force");
    EXPECT_EQ(status_in(dir), "old");
    EXPECT_EQ(entries(base), std::vector<std::string>{"run"}); // no partial left behind
}

TEST(RunDirectory, ForceReplacesOnlyAtCommit) {
    const auto base = scratch();
    const auto dir = base / "run";
    fs::create_directory(dir);
    write_result(dir / "result.json", "old");
    write_text(dir / "old_only.txt", "x");
    {
        RunDirectory rd(dir, /*force=*/true);
        EXPECT_EQ(status_in(dir), "old");
        write_result(rd.file("result.json"), "new");
        EXPECT_EQ(status_in(dir), "old"); // still there while the run is in progress
        rd.commit();
    }
    EXPECT_EQ(status_in(dir), "new");
    EXPECT_FALSE(fs::exists(dir / "old_only.txt"));
    EXPECT_EQ(entries(base), std::vector<std::string>{"run"}); // old copy and partial deleted
}

TEST(RunDirectory, ForcedButUncommittedRunKeepsTheOldResult) {
    const auto base = scratch();
    const auto dir = base / "run";
    fs::create_directory(dir);
    write_result(dir / "result.json", "old");
    {
        RunDirectory rd(dir, true);
        write_result(rd.file("result.json"), "half");
    } // e.g. an exception unwound the run
    EXPECT_EQ(status_in(dir), "old");
    EXPECT_EQ(entries(base), std::vector<std::string>{"run"});
}

TEST(RunDirectory, EmptyExistingDirectoryIsUsedForeignOneRefused) {
    const auto base = scratch();
    fs::create_directory(base / "empty");
    {
        RunDirectory rd(base / "empty");
        write_result(rd.file("result.json"), "ok");
        rd.commit();
    }
    EXPECT_EQ(status_in(base / "empty"), "ok");

    fs::create_directory(base / "home");
    write_text(base / "home" / "thesis.tex", "precious");
    expect_throw_containing<RunDirError>([&] { RunDirectory rd(base / "home", true); },
                                         "not a run directory");
    EXPECT_EQ(slurp(base / "home" / "thesis.tex"), "precious");
    write_text(base / "file", "x");
    expect_throw_containing<RunDirError>([&] { RunDirectory rd(base / "file", true); },
                                         "not a directory");
}

TEST(RunDirectory, FailedRunNeverReplacesASuccessfulOne) {
    const auto base = scratch();
    // No earlier run: the failure lands in DIR, marked.
    {
        RunDirectory rd(base / "a");
        write_result(rd.file("result.json"), "failed");
        EXPECT_EQ(rd.commit_failed(), base / "a");
    }
    EXPECT_EQ(status_in(base / "a"), "failed");
    EXPECT_TRUE(fs::exists(base / "a" / "FAILED"));
    EXPECT_EQ(inspect_run_dir(base / "a"), RunDirState::failed);
    expect_throw_containing<RunDirError>([&] { RunDirectory rd(base / "a"); }, "--force");

    // An earlier failure is replaced by a later success (with force).
    {
        RunDirectory rd(base / "a", true);
        write_result(rd.file("result.json"), "ok");
        rd.commit();
    }
    EXPECT_EQ(status_in(base / "a"), "ok");
    EXPECT_FALSE(fs::exists(base / "a" / "FAILED"));
    EXPECT_EQ(inspect_run_dir(base / "a"), RunDirState::succeeded);

    // A failure with force next to a success goes to DIR.failed (twice: the second replaces).
    for (const char* status : {"failed1", "failed2"}) {
        RunDirectory rd(base / "a", true);
        write_result(rd.file("result.json"), status);
        EXPECT_EQ(rd.commit_failed(), base / "a.failed");
        EXPECT_EQ(status_in(base / "a.failed"), status);
    }
    EXPECT_EQ(status_in(base / "a"), "ok");
    EXPECT_EQ(entries(base), (std::vector<std::string>{"a", "a.failed"}));
}

TEST(RunDirectory, RunCompletedMeanwhileIsNotClobbered) {
    const auto base = scratch();
    const auto dir = base / "run";
    RunDirectory rd(dir);
    write_result(rd.file("result.json"), "mine");
    fs::create_directory(dir); // another process finished the same run first
    write_result(dir / "result.json", "theirs");
    expect_throw_containing<RunDirError>([&] { rd.commit(); }, rd.path().string());
    EXPECT_EQ(status_in(dir), "theirs");
    EXPECT_EQ(status_in(rd.path()), "mine"); // kept, not lost
    EXPECT_FALSE(rd.committed());
    fs::remove_all(rd.path());
}

TEST(RunDirectory, OnePartialPerProcessAndStaleOnesAreReplaced) {
    const auto base = scratch();
    const auto dir = base / "run";
    fs::create_directory(partial_of(dir)); // left by a crashed process with our pid
    write_text(partial_of(dir) / "stale.vtu", "x");
    RunDirectory rd(dir);
    EXPECT_TRUE(fs::is_empty(rd.path()));
    expect_throw_containing<RunDirError>([&] { RunDirectory again(dir); }, "already");
    EXPECT_TRUE(fs::is_directory(rd.path())); // the failed second one did not delete ours
}

TEST(RunDirectory, UnwritableLocationsAreRunDirErrors) {
    const auto base = scratch();
    write_text(base / "regular_file", "x");
    expect_throw_containing<RunDirError>([&] { RunDirectory rd(base / "regular_file" / "run"); },
                                         "regular_file");
    expect_throw_containing<RunDirError>([] { RunDirectory rd("/proc/perisif_test_run"); },
                                         "/proc/perisif_test_run");
    expect_throw_containing<RunDirError>([] { RunDirectory rd("/"); }, "/");
    // Parents that do not exist yet are created.
    RunDirectory rd(base / "deep" / "er" / "run");
    EXPECT_TRUE(fs::is_directory(base / "deep" / "er"));
}

TEST(RunDirectory, PeakRssIsPlausibleAndGrows) {
    const double before = peak_rss_bytes();
    ASSERT_TRUE(std::isfinite(before));
    EXPECT_GT(before, 1e5);
    const std::size_t bytes = 256u << 20;
    std::vector<char> block(bytes, 1); // touched, so resident
    EXPECT_GE(peak_rss_bytes(), static_cast<double>(bytes));
    EXPECT_EQ(block[bytes / 2], 1);
}
