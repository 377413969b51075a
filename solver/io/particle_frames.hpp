#pragma once
// Particle states written by another code, one frame per output time, for `perisif post`
// (docs/exchange-format.md describes both inputs):
//   - LAMMPS text dumps (dump custom): the columns are found by their names in the
//     "ITEM: ATOMS" header, in any order; a file may hold any number of frames, the files in
//     any order (the frames are taken by increasing timestep);
//   - the exchange format: .vtu files (or a .pvd collection of them) whose points are the
//     reference positions, with point arrays "displacement", "velocity" and optionally
//     "damage", and the time as field data "TIME" (or the .pvd's timestep).
// The readers know nothing of the scene: the post-processor maps each reference position to
// its lattice site and says when a particle is off the lattice.
#include <array>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace perisif::io {

/// Bad input in a data file: reported as "file:line: what was expected" (line 0: the file as a
/// whole) and mapped to exit status 2.
class DataFileError : public std::runtime_error {
public:
    DataFileError(std::string file, long line, const std::string& message);
    const std::string& file() const { return file_; }
    long line() const { return line_; }

private:
    std::string file_;
    long line_;
};

/// One output time of every particle.
struct ParticleFrame {
    std::string file;           ///< where it was read from
    long step = -1;             ///< LAMMPS TIMESTEP (-1: not given, as in .vtu files)
    std::optional<double> time; ///< s (LAMMPS "ITEM: TIME", .vtu "TIME", .pvd timestep)
    std::vector<std::array<double, 3>> reference, displacement, velocity;
    std::vector<double> damage; ///< empty when the file has none
    bool has_velocity = false;
    /// The line of each particle in `file` (LAMMPS dumps; 0 for .vtu), and of the column header
    /// ("ITEM: ATOMS ..."), for error messages.
    std::vector<long> line;
    long header_line = 0;
    std::size_t size() const { return reference.size(); }
};

/// The column names a LAMMPS dump may use for each quantity, in the order they are tried
/// (docs/exchange-format.md). Reference positions may also come from the current position
/// minus the displacement, and the displacement from the current minus the reference position.
struct DumpColumns {
    static const std::vector<std::array<const char*, 3>> reference, displacement, position,
        velocity;
    static const std::vector<const char*> damage;
};

/// Reads LAMMPS text dumps frame by frame, in increasing timestep over all files. The
/// constructor reads the first header of every file (DataFileError for an unreadable file or
/// one without a frame); next() reads and checks one whole frame: every header item, the
/// number of atoms (a file that ends early is truncated), the columns, every value.
class LammpsDumpReader {
public:
    explicit LammpsDumpReader(std::vector<std::filesystem::path> files);
    /// The next frame, or false after the last. Timesteps must increase strictly.
    bool next(ParticleFrame& frame);
    std::size_t files() const { return files_.size(); }

private:
    struct Source {
        std::filesystem::path path;
        long first_step = 0;
    };
    /// A frame's header: the atom count, the box and the ATOMS columns.
    struct Header {
        long natoms = -1, step_line = 0;
        bool have_step = false;
        std::array<bool, 3> periodic{};
        std::array<double, 3> box_len{};
        std::vector<std::string> cols;
    };
    bool open_next_file();
    bool read_line(std::string& s);
    [[noreturn]] void fail(const std::string& message) const;
    /// The header items from `s` (the first, already read) to ITEM: ATOMS; sets the frame's
    /// step, time and header line.
    Header read_header(ParticleFrame& f, std::string& s);
    /// The header's atom rows into the frame.
    void read_atoms(ParticleFrame& f, const Header& h);
    std::vector<Source> files_;
    std::size_t current_ = 0;
    std::ifstream in_;
    std::string name_;
    long line_ = 0;
    long last_step_ = -1;
    std::string last_file_;
};

/// The frames of the exchange format: each argument a .vtu file or a .pvd collection (its
/// DataSets in order, the timestep attribute as the time when a file has no "TIME").
/// Reads one frame at a time.
class VtuFrameReader {
public:
    explicit VtuFrameReader(const std::vector<std::filesystem::path>& files);
    bool next(ParticleFrame& frame);
    std::size_t frames() const { return entries_.size(); }

private:
    struct Entry {
        std::filesystem::path path;
        std::optional<double> time;
    };
    std::vector<Entry> entries_;
    std::size_t current_ = 0;
};

/// What a LAMMPS log says about the run (zeros where it says nothing): the version line, the
/// "Loop time of T on P procs for N steps with A atoms" lines (summed: several runs or
/// minimisations) and "total # of bonds".
struct LammpsLog {
    std::string version;
    double loop_time_s = 0;
    int procs = 0;
    long steps = 0, atoms = 0, bonds = 0;
    int runs = 0;               ///< loop-time lines found
    double cpu_use_percent = 0; ///< the last "% CPU use" line (LAMMPS' share of its cores)
};
LammpsLog read_lammps_log(const std::filesystem::path& path); ///< DataFileError if unreadable

} // namespace perisif::io
