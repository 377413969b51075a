#include "io/particle_frames.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <fmt/std.h>

#include "io/vtk_fields.hpp"

namespace perisif::io {

DataFileError::DataFileError(std::string file, long line, const std::string& message)
    : std::runtime_error(line > 0 ? fmt::format("{}:{}: {}", file, line, message)
                                  : fmt::format("{}: {}", file, message)),
      file_(std::move(file)), line_(line) {}

const std::vector<std::array<const char*, 3>> DumpColumns::reference = {{"x0", "y0", "z0"},
                                                                        {"v_x0", "v_y0", "v_z0"}};
const std::vector<std::array<const char*, 3>> DumpColumns::displacement = {
    {"ux", "uy", "uz"},
    {"v_ux", "v_uy", "v_uz"},
    {"c_u[1]", "c_u[2]", "c_u[3]"},
    {"c_disp[1]", "c_disp[2]", "c_disp[3]"},
    {"c_displace[1]", "c_displace[2]", "c_displace[3]"}};
const std::vector<std::array<const char*, 3>> DumpColumns::position = {{"xu", "yu", "zu"},
                                                                       {"x", "y", "z"}};
const std::vector<std::array<const char*, 3>> DumpColumns::velocity = {{"vx", "vy", "vz"}};
const std::vector<const char*> DumpColumns::damage = {"damage", "c_damage", "c_dmg", "v_damage"};

namespace {

std::vector<std::string_view> split(std::string_view s) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r'))
            ++i;
        const std::size_t b = i;
        while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r')
            ++i;
        if (i > b) out.push_back(s.substr(b, i - b));
    }
    return out;
}

bool parse_double(std::string_view s, double& v) {
    const char* end = s.data() + s.size();
    auto r = std::from_chars(s.data(), end, v);
    if (r.ec == std::errc() && r.ptr == end) return true;
    // from_chars does not take "inf"/"nan" spellings LAMMPS never writes, nor a leading '+'.
    if (!s.empty() && s[0] == '+') return parse_double(s.substr(1), v);
    return false;
}

bool parse_long(std::string_view s, long& v) {
    const char* end = s.data() + s.size();
    auto r = std::from_chars(s.data(), end, v);
    return r.ec == std::errc() && r.ptr == end;
}

std::string trim(std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string_view::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return std::string(s.substr(b, e - b + 1));
}

/// The index of each of three names in the header, or nothing if any is missing.
std::optional<std::array<int, 3>> find3(const std::vector<std::string>& cols,
                                        const std::vector<std::array<const char*, 3>>& options) {
    for (const auto& o : options) {
        std::array<int, 3> idx{};
        bool all = true;
        for (int a = 0; a < 3; ++a) {
            const auto it = std::find(cols.begin(), cols.end(), o[a]);
            if (it == cols.end()) {
                all = false;
                break;
            }
            idx[a] = int(it - cols.begin());
        }
        if (all) return idx;
    }
    return std::nullopt;
}

std::string options_text(const std::vector<std::array<const char*, 3>>& options) {
    std::string s;
    for (std::size_t i = 0; i < options.size(); ++i) {
        if (i) s += i + 1 == options.size() ? " or " : ", ";
        s += fmt::format("{} {} {}", options[i][0], options[i][1], options[i][2]);
    }
    return s;
}

} // namespace

LammpsDumpReader::LammpsDumpReader(std::vector<std::filesystem::path> files) {
    if (files.empty()) throw DataFileError("--lammps", 0, "no dump file given");
    for (auto& p : files) {
        std::ifstream in(p);
        if (!in) throw DataFileError(p.string(), 0, "cannot open the dump file");
        std::string s;
        long ln = 0;
        bool found = false;
        long step = 0;
        while (std::getline(in, s)) {
            ++ln;
            if (trim(s) == "ITEM: TIMESTEP") {
                if (!std::getline(in, s) || !parse_long(trim(s), step))
                    throw DataFileError(p.string(), ln + 1,
                                        "ITEM: TIMESTEP: expected an integer timestep");
                found = true;
                break;
            }
            if (ln > 20) break; // a dump's first frame starts within its first lines
        }
        if (!found)
            throw DataFileError(p.string(), 0,
                                "not a LAMMPS text dump: no 'ITEM: TIMESTEP' in its first lines "
                                "(expected a dump custom file)");
        files_.push_back({p, step});
    }
    std::stable_sort(files_.begin(), files_.end(),
                     [](const Source& a, const Source& b) { return a.first_step < b.first_step; });
}

bool LammpsDumpReader::open_next_file() {
    if (in_.is_open()) in_.close();
    if (current_ >= files_.size()) return false;
    name_ = files_[current_].path.string();
    in_.open(files_[current_].path);
    if (!in_) throw DataFileError(name_, 0, "cannot open the dump file");
    line_ = 0;
    ++current_;
    return true;
}

bool LammpsDumpReader::read_line(std::string& s) {
    if (!std::getline(in_, s)) return false;
    ++line_;
    return true;
}

void LammpsDumpReader::fail(const std::string& message) const {
    throw DataFileError(name_, line_, message);
}

bool LammpsDumpReader::next(ParticleFrame& f) {
    f = ParticleFrame{};
    std::string s;
    // Skip to the next frame's first item, opening the next file at the end of one.
    for (;;) {
        if (!in_.is_open() && !open_next_file()) return false;
        if (read_line(s)) {
            if (trim(s).empty()) continue;
            break;
        }
        in_.close();
        if (current_ >= files_.size()) return false;
    }
    f.file = name_;
    const Header h = read_header(f, s);
    read_atoms(f, h);
    last_step_ = f.step;
    last_file_ = name_;
    return true;
}

LammpsDumpReader::Header LammpsDumpReader::read_header(ParticleFrame& f, std::string& s) {
    Header h;
    for (;;) {
        const std::string item = trim(s);
        if (item.rfind("ITEM:", 0) != 0)
            fail(fmt::format("expected an 'ITEM:' line of a dump header, found '{}'",
                             item.substr(0, 60)));
        const std::string what = trim(std::string_view(item).substr(5));
        auto value_line = [&](const char* expected) {
            if (!read_line(s))
                fail(fmt::format("the file ends after '{}' (expected {}): truncated file", item,
                                 expected));
            return trim(s);
        };
        if (what == "TIMESTEP") {
            if (!parse_long(value_line("the timestep"), f.step))
                fail("ITEM: TIMESTEP: expected an integer timestep");
            h.have_step = true;
            h.step_line = line_;
        } else if (what == "TIME") {
            double t;
            if (!parse_double(value_line("the time"), t)) fail("ITEM: TIME: expected a number");
            f.time = t;
        } else if (what == "UNITS") {
            const std::string u = value_line("the unit style");
            if (u != "si")
                fail(fmt::format("ITEM: UNITS: the dump is in LAMMPS units '{}': expected 'si' "
                                 "(units si: m, s, kg, as the scene)",
                                 u));
        } else if (what == "NUMBER OF ATOMS") {
            if (!parse_long(value_line("the number of atoms"), h.natoms) || h.natoms < 0)
                fail("ITEM: NUMBER OF ATOMS: expected a non-negative integer");
        } else if (what.rfind("BOX BOUNDS", 0) == 0) {
            // "BOX BOUNDS xx yy zz" with pp (periodic), ff, ss, fs...; triclinic adds xy xz yz.
            const auto flags = split(what);
            for (int a = 0; a < 3; ++a) {
                const std::string b = value_line("three lines of box bounds");
                const auto v = split(b);
                double lo, hi;
                if (v.size() < 2 || !parse_double(v[0], lo) || !parse_double(v[1], hi))
                    fail("ITEM: BOX BOUNDS: expected 'lo hi' on each of three lines");
                h.box_len[a] = hi - lo;
                const std::size_t fi =
                    2 + std::size_t(a) + (flags.size() == 8 ? 3 : 0); // after "xy xz yz"
                h.periodic[a] = fi < flags.size() && flags[fi] == "pp";
            }
        } else if (what.rfind("ATOMS", 0) == 0) {
            const auto parts = split(what);
            for (std::size_t c = 1; c < parts.size(); ++c)
                h.cols.emplace_back(parts[c]);
            break;
        } else {
            fail(fmt::format("unknown dump item '{}' (expected TIMESTEP, TIME, UNITS, NUMBER OF "
                             "ATOMS, BOX BOUNDS or ATOMS)",
                             what));
        }
        if (!read_line(s))
            fail(fmt::format("the file ends inside a frame header (after '{}'): truncated file",
                             item));
    }
    f.header_line = line_;
    if (!h.have_step) fail("the frame header has no ITEM: TIMESTEP");
    if (h.natoms < 0) fail("the frame header has no ITEM: NUMBER OF ATOMS");
    if (h.cols.empty()) fail("ITEM: ATOMS names no column (expected a dump custom file)");
    if (f.step <= last_step_)
        throw DataFileError(
            name_, h.step_line,
            fmt::format("timestep {} follows timestep {} (of {}): expected each timestep once, "
                        "in increasing order over all files",
                        f.step, last_step_, last_file_));

    return h;
}

void LammpsDumpReader::read_atoms(ParticleFrame& f, const Header& h) {
    // Which columns hold what (docs/exchange-format.md).
    const std::vector<std::string>& cols = h.cols;
    const std::string found = fmt::format("the header names: {}", fmt::join(cols, " "));
    const auto ref = find3(cols, DumpColumns::reference);
    const auto disp = find3(cols, DumpColumns::displacement);
    const auto pos = find3(cols, DumpColumns::position);
    const auto vel = find3(cols, DumpColumns::velocity);
    int dmg = -1;
    for (const char* d : DumpColumns::damage)
        if (auto it = std::find(cols.begin(), cols.end(), d); it != cols.end() && dmg < 0)
            dmg = int(it - cols.begin());
    if (!ref && !(pos && disp))
        fail(fmt::format("ITEM: ATOMS: no reference positions: expected columns {} (or the "
                         "current positions {} with a displacement); {}",
                         options_text(DumpColumns::reference), options_text(DumpColumns::position),
                         found));
    if (!disp && !(pos && ref))
        fail(fmt::format("ITEM: ATOMS: no displacement: expected columns {} (or the current "
                         "positions {} with reference positions); {}",
                         options_text(DumpColumns::displacement),
                         options_text(DumpColumns::position), found));
    f.has_velocity = vel.has_value();
    const std::size_t n = std::size_t(h.natoms);
    f.reference.resize(n);
    f.displacement.resize(n);
    f.velocity.assign(n, {0, 0, 0});
    if (dmg >= 0) f.damage.resize(n);
    f.line.resize(n);
    std::string s;
    std::vector<double> row(cols.size());
    for (std::size_t p = 0; p < n; ++p) {
        if (!read_line(s))
            fail(fmt::format("the frame at timestep {} (header at line {}) ends after {} of {} "
                             "atoms: truncated file",
                             f.step, f.header_line, p, h.natoms));
        const auto v = split(s);
        if (v.size() < cols.size() && in_.peek() == std::ifstream::traits_type::eof())
            fail(fmt::format("the file ends inside atom {} of {} of the frame at timestep {} "
                             "(expected {} values, found {}): truncated file",
                             p + 1, h.natoms, f.step, cols.size(), v.size()));
        if (v.size() != cols.size())
            fail(fmt::format("expected {} values ({}), found {}{}", cols.size(),
                             fmt::join(cols, " "), v.size(),
                             v.size() < cols.size() ? " (a truncated line?)" : ""));
        for (std::size_t c = 0; c < v.size(); ++c)
            if (!parse_double(v[c], row[c]))
                fail(fmt::format("column '{}': '{}' is not a number", cols[c], v[c]));
        f.line[p] = line_;
        for (int a = 0; a < 3; ++a) {
            const double x = pos ? row[std::size_t((*pos)[a])] : 0.0;
            if (disp) f.displacement[p][a] = row[std::size_t((*disp)[a])];
            if (ref) {
                f.reference[p][a] = row[std::size_t((*ref)[a])];
            } else {
                f.reference[p][a] = x - f.displacement[p][a];
            }
            if (!disp) {
                // Current minus reference position, the nearest periodic image.
                double d = x - f.reference[p][a];
                if (h.periodic[a] && h.box_len[a] > 0) d -= h.box_len[a] * std::nearbyint(d / h.box_len[a]);
                f.displacement[p][a] = d;
            }
            if (vel) f.velocity[p][a] = row[std::size_t((*vel)[a])];
        }
        if (dmg >= 0) f.damage[p] = row[std::size_t(dmg)];
    }
}

namespace {

/// The DataSets of a .pvd collection: (file relative to the .pvd, timestep).
std::vector<std::pair<std::filesystem::path, std::optional<double>>>
read_pvd(const std::filesystem::path& pvd) {
    std::ifstream in(pvd);
    if (!in) throw DataFileError(pvd.string(), 0, "cannot open the .pvd collection");
    std::vector<std::pair<std::filesystem::path, std::optional<double>>> out;
    const std::regex dataset(R"(<DataSet\b([^>]*)>)");
    const std::regex file_attr(R"(\bfile\s*=\s*\"([^\"]*)\")");
    const std::regex time_attr(R"(\btimestep\s*=\s*\"([^\"]*)\")");
    std::string s;
    long ln = 0;
    bool collection = false;
    while (std::getline(in, s)) {
        ++ln;
        if (s.find("<Collection") != std::string::npos) collection = true;
        for (std::sregex_iterator it(s.begin(), s.end(), dataset), end; it != end; ++it) {
            const std::string attrs = (*it)[1];
            std::smatch fm, tm;
            if (!std::regex_search(attrs, fm, file_attr))
                throw DataFileError(pvd.string(), ln, "DataSet: expected a file=\"...\" attribute");
            std::optional<double> t;
            if (std::regex_search(attrs, tm, time_attr)) {
                double v;
                if (!parse_double(trim(tm[1].str()), v))
                    throw DataFileError(
                        pvd.string(), ln,
                        fmt::format("DataSet: timestep \"{}\" is not a number", tm[1].str()));
                t = v;
            }
            out.emplace_back(pvd.parent_path() / fm[1].str(), t);
        }
    }
    if (!collection || out.empty())
        throw DataFileError(pvd.string(), 0,
                            "not a ParaView collection: expected <Collection> with <DataSet "
                            "timestep=\"...\" file=\"....vtu\"/> entries");
    return out;
}

const FieldFrame::Vector* find_vector(const FieldFrame& f,
                                      std::initializer_list<const char*> names) {
    for (const char* n : names)
        for (const auto& v : f.vectors)
            if (v.name == n) return &v;
    return nullptr;
}

const FieldFrame::Scalar* find_scalar(const FieldFrame& f,
                                      std::initializer_list<const char*> names) {
    for (const char* n : names)
        for (const auto& v : f.scalars)
            if (v.name == n) return &v;
    return nullptr;
}

} // namespace

VtuFrameReader::VtuFrameReader(const std::vector<std::filesystem::path>& files) {
    if (files.empty()) throw DataFileError("--fields", 0, "no field file given");
    for (const auto& p : files) {
        if (!std::filesystem::is_regular_file(p))
            throw DataFileError(p.string(), 0, "no such file (expected a .vtu or .pvd file)");
        if (p.extension() == ".pvd") {
            for (auto& [file, t] : read_pvd(p))
                entries_.push_back({file, t});
        } else if (p.extension() == ".vtu") {
            entries_.push_back({p, std::nullopt});
        } else {
            throw DataFileError(p.string(), 0,
                                "expected a .vtu file or a .pvd collection of them "
                                "(docs/exchange-format.md)");
        }
    }
}

bool VtuFrameReader::next(ParticleFrame& f) {
    f = ParticleFrame{};
    if (current_ >= entries_.size()) return false;
    const Entry& e = entries_[current_++];
    FieldFrame fr;
    try {
        fr = read_vtu(e.path);
    } catch (const std::runtime_error& err) {
        throw DataFileError(e.path.string(), 0, err.what());
    }
    f.file = e.path.string();
    // The writer's TIME (read_vtu gives 0 when absent), else the collection's timestep.
    f.time = e.time ? *e.time : fr.time;
    const auto* u = find_vector(fr, {"displacement", "Displacement"});
    const auto* v = find_vector(fr, {"velocity", "Velocity"});
    const auto* x0 = find_vector(fr, {"reference_position", "Model_Coordinates"});
    const auto* d = find_scalar(fr, {"damage", "Damage"});
    if (!u) {
        std::vector<std::string> names;
        for (const auto& a : fr.vectors)
            names.push_back(a.name);
        throw DataFileError(
            e.path.string(), 0,
            fmt::format("no point array 'displacement' (3 components) (the file has the "
                        "3-component arrays: {})",
                        names.empty() ? std::string("none")
                                      : fmt::format("{}", fmt::join(names, ", "))));
    }
    f.reference = x0 ? x0->v : fr.points;
    f.displacement = u->v;
    f.has_velocity = v != nullptr;
    f.velocity = v ? v->v : std::vector<std::array<double, 3>>(fr.points.size(), {0, 0, 0});
    if (d) f.damage = d->v;
    f.line.assign(fr.points.size(), 0);
    return true;
}

LammpsLog read_lammps_log(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw DataFileError(path.string(), 0, "cannot open the LAMMPS log");
    LammpsLog log;
    const std::regex loop(
        R"(Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms)");
    const std::regex bonds(R"(total # of bonds = (\d+))");
    const std::regex cpu(R"(([0-9.]+)% CPU use)");
    std::string s;
    std::smatch m;
    while (std::getline(in, s)) {
        if (log.version.empty() && s.rfind("LAMMPS (", 0) == 0) log.version = trim(s);
        if (std::regex_search(s, m, loop)) {
            log.loop_time_s += std::stod(m[1]);
            log.procs = std::stoi(m[2]);
            log.steps += std::stol(m[3]);
            log.atoms = std::stol(m[4]);
            ++log.runs;
        } else if (std::regex_search(s, m, bonds)) {
            log.bonds = std::stol(m[1]);
        } else if (std::regex_search(s, m, cpu)) {
            log.cpu_use_percent = std::stod(m[1]);
        }
    }
    return log;
}

} // namespace perisif::io
