// Checkpoint files: the state, the bond states, the tip tracker, the field frames and the history
// of an interrupted run, as datasets and attributes of one HDF5 file.
#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include "io/h5_file.hpp"

namespace perisif::io {

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c,
                      const History& h) {
    H5Writer w(path);
    for (int d = 0; d < 3; ++d) {
        w.write_dataset(fmt::format("state/u{}", d), c.u[d]);
        w.write_dataset(fmt::format("state/v{}", d), c.v[d]);
    }
    w.write_dataset("state/bond", c.bond);
    w.write_dataset("state/jintegral", c.jstate);
    std::vector<double> ft;
    std::vector<std::string> fn;
    for (const auto& e : c.frames)
        ft.push_back(e.time), fn.push_back(e.file);
    w.write_dataset("frames/time", ft);
    w.write_attribute("frames/time", "files", fn);
    std::vector<std::string> names;
    for (std::size_t k = 0; k < h.columns().size(); ++k) {
        w.write_dataset(fmt::format("history/c{}", k), h.columns()[k].values);
        names.push_back(h.columns()[k].name);
    }
    w.write_attribute("history", "columns", names);
    w.write_attribute("/", "steps_done", std::int64_t{c.steps_done});
    w.write_attribute("/", "step", std::int64_t{c.step});
    w.write_attribute("/", "bonds_broken", std::int64_t{c.bonds_broken});
    w.write_attribute("/", "time", c.time);
    w.write_attribute("/", "external_work", c.work);
    w.write_attribute("/", "absorbed_energy", c.absorbed);
    w.write_attribute("/", "initial_energy", c.initial_energy);
    w.write_attribute("/", "dt", c.dt);
    w.write_attribute("/", "dt_limit", c.dt_limit);
    w.write_attribute("/", "load_steps", c.load_steps_json);
    w.commit();
}

Checkpoint read_checkpoint(const std::filesystem::path& path, History& h) {
    H5Reader r(path);
    Checkpoint c;
    for (int d = 0; d < 3; ++d) {
        c.u[d] = r.read_dataset<double>(fmt::format("state/u{}", d));
        c.v[d] = r.read_dataset<double>(fmt::format("state/v{}", d));
    }
    c.bond = r.read_dataset<uint8_t>("state/bond");
    c.jstate = r.read_dataset<double>("state/jintegral");
    const auto ft = r.read_dataset<double>("frames/time");
    const auto fn = r.read_strings_attribute("frames/time", "files");
    for (std::size_t i = 0; i < ft.size(); ++i)
        c.frames.push_back({ft[i], fn[i]});
    const auto names = r.read_strings_attribute("history", "columns");
    std::vector<std::vector<double>> cols;
    for (std::size_t k = 0; k < names.size(); ++k)
        cols.push_back(r.read_dataset<double>(fmt::format("history/c{}", k)));
    for (std::size_t row = 0; !cols.empty() && row < cols[0].size(); ++row) {
        for (std::size_t k = 0; k < names.size(); ++k)
            h.set(names[k], cols[k][row]);
        h.end_row();
    }
    c.steps_done = r.read_int_attribute("/", "steps_done");
    c.step = r.read_int_attribute("/", "step");
    c.bonds_broken = r.read_int_attribute("/", "bonds_broken");
    c.time = r.read_double_attribute("/", "time");
    c.work = r.read_double_attribute("/", "external_work");
    // Checkpoints written before absorbing layers existed carry no absorbed energy.
    c.absorbed = r.has_attribute("/", "absorbed_energy")
                     ? r.read_double_attribute("/", "absorbed_energy")
                     : 0.0;
    c.initial_energy = r.read_double_attribute("/", "initial_energy");
    c.dt = r.read_double_attribute("/", "dt");
    c.dt_limit = r.read_double_attribute("/", "dt_limit");
    c.load_steps_json = r.read_string_attribute("/", "load_steps");
    return c;
}

} // namespace perisif::io
