#include "io/vtk_fields.hpp"

#include "io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/std.h>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

namespace perisif::io {
namespace {

// Row-major 3x3 position of each stored component (xx yy zz xy yz xz); both triangles filled.
constexpr std::array<std::array<int, 2>, 6> tensor_slots{
    {{0, 0}, {4, 4}, {8, 8}, {1, 3}, {5, 7}, {2, 6}}};

void validate(const FieldFrame& f) {
    std::set<std::string> names;
    const auto check = [&](const std::string& name, std::size_t size) {
        if (name.empty()) throw std::invalid_argument("write_vtu: a field has an empty name");
        if (!names.insert(name).second)
            throw std::invalid_argument(fmt::format("write_vtu: field name '{}' used twice", name));
        if (size != f.points.size())
            throw std::invalid_argument(fmt::format(
                "write_vtu: field '{}' has {} values for {} points", name, size, f.points.size()));
    };
    for (const auto& s : f.scalars)
        check(s.name, s.v.size());
    for (const auto& v : f.vectors)
        check(v.name, v.v.size());
    for (const auto& t : f.tensors)
        check(t.name, t.v.size());
    // "TIME"/"TimeValue" are field data, not point data, so they do not clash with field names.
}

vtkSmartPointer<vtkDoubleArray> make_array(const std::string& name, int components,
                                           std::size_t tuples) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name.c_str());
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
    return a;
}

vtkSmartPointer<vtkDoubleArray> time_array(const char* name, double time) {
    auto a = make_array(name, 1, 1);
    a->SetValue(0, time);
    return a;
}

vtkSmartPointer<vtkUnstructuredGrid> to_grid(const FieldFrame& f) {
    const std::size_t n = f.points.size();
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();

    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble(); // particle positions must not lose precision
    points->SetNumberOfPoints(static_cast<vtkIdType>(n));
    for (std::size_t i = 0; i < n; ++i)
        points->SetPoint(static_cast<vtkIdType>(i), f.points[i].data());
    grid->SetPoints(points);

    // One VTK_VERTEX per particle, built directly as offsets/connectivity arrays (VTK 9 layout).
    vtkNew<vtkIdTypeArray> offsets;
    vtkNew<vtkIdTypeArray> connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(n + 1));
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(n));
    for (std::size_t i = 0; i <= n; ++i)
        offsets->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(i));
    for (std::size_t i = 0; i < n; ++i)
        connectivity->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(i));
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    grid->SetCells(VTK_VERTEX, cells);

    vtkPointData* pd = grid->GetPointData();
    for (const auto& s : f.scalars) {
        auto a = make_array(s.name, 1, n);
        std::copy(s.v.begin(), s.v.end(), a->GetPointer(0));
        pd->AddArray(a);
    }
    for (const auto& v : f.vectors) {
        auto a = make_array(v.name, 3, n);
        double* out = a->GetPointer(0);
        for (std::size_t i = 0; i < n; ++i)
            std::copy(v.v[i].begin(), v.v[i].end(), out + 3 * i);
        pd->AddArray(a);
    }
    for (const auto& t : f.tensors) {
        auto a = make_array(t.name, 9, n);
        double* out = a->GetPointer(0);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t c = 0; c < 6; ++c)
                for (int slot : tensor_slots[c])
                    out[9 * i + slot] = t.v[i][c];
        pd->AddArray(a);
    }
    // Active attributes make ParaView pick sensible defaults for colouring and glyphs.
    if (!f.scalars.empty()) pd->SetActiveScalars(f.scalars.front().name.c_str());
    if (!f.vectors.empty()) pd->SetActiveVectors(f.vectors.front().name.c_str());
    if (!f.tensors.empty()) pd->SetActiveTensors(f.tensors.front().name.c_str());

    grid->GetFieldData()->AddArray(time_array("TIME", f.time));
    grid->GetFieldData()->AddArray(time_array("TimeValue", f.time));
    return grid;
}

// Collects VTK error messages of one reader/writer. An observed ErrorEvent is not printed to
// stderr, so the message ends up in our exception instead.
class VtkErrors {
public:
    explicit VtkErrors(vtkObject* watched) {
        callback_->SetClientData(&messages_);
        callback_->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
            auto& messages = *static_cast<std::string*>(client);
            if (!messages.empty()) messages += "; ";
            std::string msg = call ? static_cast<const char*>(call) : "unknown VTK error";
            msg.erase(msg.find_last_not_of(" \n") + 1);
            messages += msg;
        });
        watched->AddObserver(vtkCommand::ErrorEvent, callback_);
    }
    bool any() const { return !messages_.empty(); }
    const std::string& messages() const { return messages_; }

private:
    std::string messages_;
    vtkNew<vtkCallbackCommand> callback_;
};

std::string xml_escape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

} // namespace

void write_vtu(const std::filesystem::path& path, const FieldFrame& frame) {
    validate(frame);
    const auto tmp = tmp_path_for(path);
    // Probe the location ourselves: VTK would only print to stderr and return 0.
    if (!std::ofstream(tmp, std::ios::binary | std::ios::trunc))
        throw std::runtime_error(fmt::format("cannot write {}: cannot create {}", path, tmp));

    auto grid = to_grid(frame);
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    VtkErrors errors(writer);
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff(); // raw binary, not base64
    writer->SetCompressorTypeToZLib();
    writer->SetHeaderTypeToUInt64(); // frames above 4 GiB of data
    if (writer->Write() != 1 || writer->GetErrorCode() != 0 || errors.any()) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(
            fmt::format("cannot write {}: VTK writer failed: {}", path, errors.messages()));
    }
    commit_tmp_file(tmp, path);
}

namespace {
/// The Source attributes of a .pvtu's Piece elements, in order.
std::vector<std::string> pvtu_pieces(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(fmt::format("cannot read {}: no such file", path));
    const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> out;
    for (std::size_t at = xml.find("<Piece"); at != std::string::npos;
         at = xml.find("<Piece", at + 1)) {
        const std::size_t a = xml.find("Source=\"", at);
        const std::size_t b = a == std::string::npos ? a : xml.find('"', a + 8);
        if (b == std::string::npos)
            throw std::runtime_error(fmt::format("cannot read {}: a Piece without Source", path));
        out.push_back(xml.substr(a + 8, b - a - 8));
    }
    if (out.empty()) throw std::runtime_error(fmt::format("cannot read {}: no Piece", path));
    return out;
}
} // namespace

void write_pvtu(const std::filesystem::path& path, const FieldFrame& layout,
                const std::vector<std::string>& pieces) {
    auto arrays = [&](const char* indent) {
        std::string x;
        auto one = [&](const std::string& name, int nc) {
            x += fmt::format("{}<PDataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\"/>\n",
                             indent, xml_escape(name), nc);
        };
        for (const auto& a : layout.scalars)
            one(a.name, 1);
        for (const auto& a : layout.vectors)
            one(a.name, 3);
        for (const auto& a : layout.tensors)
            one(a.name, 9);
        return x;
    };
    std::string xml = "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
                      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
                      "  <PUnstructuredGrid GhostLevel=\"0\">\n"
                      "    <PPointData>\n";
    xml += arrays("      ");
    xml += "    </PPointData>\n"
           "    <PPoints>\n"
           "      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n"
           "    </PPoints>\n";
    for (const auto& p : pieces)
        xml += fmt::format("    <Piece Source=\"{}\"/>\n", xml_escape(p));
    xml += "  </PUnstructuredGrid>\n</VTKFile>\n";
    write_file_atomic(path, xml);
}

FieldFrame read_vtu(const std::filesystem::path& path) {
    if (path.extension() == ".pvtu") {
        // The pieces in order, their points and arrays concatenated (the arrays by name).
        FieldFrame all;
        bool first = true;
        for (const auto& src : pvtu_pieces(path)) {
            FieldFrame f = read_vtu(path.parent_path() / src);
            if (first) {
                all = std::move(f);
                first = false;
                continue;
            }
            auto join = [&](auto& into, auto& from) {
                if (into.size() != from.size())
                    throw std::runtime_error(fmt::format("cannot read {}: the pieces hold other arrays", path));
                for (std::size_t a = 0; a < into.size(); ++a) {
                    if (into[a].name != from[a].name)
                        throw std::runtime_error(fmt::format("cannot read {}: the pieces hold other arrays", path));
                    into[a].v.insert(into[a].v.end(), from[a].v.begin(), from[a].v.end());
                }
            };
            all.points.insert(all.points.end(), f.points.begin(), f.points.end());
            join(all.scalars, f.scalars);
            join(all.vectors, f.vectors);
            join(all.tensors, f.tensors);
        }
        return all;
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw std::runtime_error(fmt::format("cannot read {}: no such file", path));
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    VtkErrors errors(reader);
    if (!reader->CanReadFile(path.c_str()))
        throw std::runtime_error(fmt::format("cannot read {}: not a VTK unstructured grid", path));
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkUnstructuredGrid* grid = reader->GetOutput();
    if (reader->GetErrorCode() != 0 || errors.any() || grid == nullptr)
        throw std::runtime_error(
            fmt::format("cannot read {}: VTK reader failed: {}", path, errors.messages()));

    FieldFrame f;
    const vtkIdType n = grid->GetNumberOfPoints();
    f.points.resize(static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
        grid->GetPoint(i, f.points[static_cast<std::size_t>(i)].data());

    vtkPointData* pd = grid->GetPointData();
    for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
        vtkDataArray* arr = pd->GetArray(a);
        if (arr == nullptr) continue; // a string or other non-numeric array
        const std::string name = arr->GetName() ? arr->GetName() : "";
        const int nc = arr->GetNumberOfComponents();
        if (nc == 1) {
            auto& s = f.scalars.emplace_back(FieldFrame::Scalar{name, {}});
            for (vtkIdType i = 0; i < n; ++i)
                s.v.push_back(arr->GetComponent(i, 0));
        } else if (nc == 3) {
            auto& v = f.vectors.emplace_back(FieldFrame::Vector{name, {}});
            for (vtkIdType i = 0; i < n; ++i)
                v.v.push_back(
                    {arr->GetComponent(i, 0), arr->GetComponent(i, 1), arr->GetComponent(i, 2)});
        } else if (nc == 9 || nc == 6) {
            auto& t = f.tensors.emplace_back(FieldFrame::Tensor{name, {}});
            for (vtkIdType i = 0; i < n; ++i) {
                std::array<double, 6> c{};
                for (std::size_t k = 0; k < 6; ++k)
                    c[k] = arr->GetComponent(i, nc == 9 ? tensor_slots[k][0] : static_cast<int>(k));
                t.v.push_back(c);
            }
        } else {
            throw std::runtime_error(
                fmt::format("cannot read {}: point array '{}' has {} components", path, name, nc));
        }
    }

    vtkFieldData* fd = grid->GetFieldData();
    for (const char* time_name : {"TIME", "TimeValue"}) {
        if (vtkDataArray* t = fd ? fd->GetArray(time_name) : nullptr;
            t && t->GetNumberOfTuples() > 0) {
            f.time = t->GetComponent(0, 0);
            break;
        }
    }
    return f;
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
    std::string xml = "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                      "  <Collection>\n";
    for (const auto& e : entries) {
        if (!std::isfinite(e.time))
            throw std::invalid_argument(
                fmt::format("write_pvd {}: non-finite time for {}", path, e.file));
        // {} prints the shortest representation that reads back to the same double.
        xml += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                           e.time, xml_escape(e.file));
    }
    xml += "  </Collection>\n</VTKFile>\n";
    write_file_atomic(path, xml);
}

} // namespace perisif::io
