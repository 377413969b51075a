#pragma once
// The scene format's reader, for the scene itself (scene.cpp) and for the programs that own a
// table of it ([fem]: the deal.II references). Every key is read through a Section, which
// records what it read (so unknown keys, misspellings and --set overrides that name no key are
// caught), fills in the default when the key is absent, writes the value into the resolved
// table and reports errors as "file:line: key: expected ..." (or "--set key=value: ..." for a
// value the command line set).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "scene/scene.hpp"

namespace perisif {

/// A scene file as parsed, kept with the Scene read from it (Scene::source).
struct SceneSource {
    std::string file;                             ///< the label errors name
    toml::table root;                             ///< with the overrides applied
    std::map<std::string, std::string> overrides; ///< key path → "--set key=value"
};

} // namespace perisif

namespace perisif::scene_reader {

inline std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min(
                {prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

inline std::string suggestion(const std::string& key, const std::vector<std::string>& known) {
    std::string best;
    std::size_t best_d = 3; // suggest only close matches (≤ 2 edits)
    for (const auto& k : known) {
        const std::size_t d = edit_distance(key, k);
        if (d < best_d) best_d = d, best = k;
    }
    return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

inline std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v)
        s += (s.empty() ? "" : ", ") + x;
    return s;
}

/// Shared state of one parse: the file label, the keys read (for --set checks).
struct Context {
    std::string file;
    std::set<std::string> read_keys;
    std::map<std::string, std::string> overrides; ///< key path → "--set key=value"
};

/// One TOML table being read. Keys are read with typed getters; finish() rejects the rest.
class Section {
public:
    Section(Context& ctx, const toml::table* in, toml::table& out, std::string path)
        : ctx_(ctx), in_(in), out_(out), path_(std::move(path)) {}

    std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
    int line_of(const std::string& k) const {
        if (!in_) return 0;
        const toml::node* n = in_->get(k);
        return n ? static_cast<int>(n->source().begin.line) : line();
    }
    int line() const { return in_ ? static_cast<int>(in_->source().begin.line) : 0; }
    bool has(const std::string& k) const { return in_ && in_->contains(k); }
    [[noreturn]] void fail(const std::string& k, const std::string& msg) const {
        const toml::node* n = in_ ? in_->get(k) : nullptr;
        const std::string label = override_label(key(k));
        throw SceneError(ctx_.file,
                         n && label.empty() ? static_cast<int>(n->source().begin.line) : line(),
                         key(k), label + msg);
    }

    /// A required key is absent: if an unknown key of this table is a near miss, report that
    /// (the user misspelt it), else report the missing key.
    [[noreturn]] void missing(const std::string& k, const std::string& expected) const {
        if (in_)
            for (const auto& [name, node] : *in_) {
                const std::string n(name.str());
                if (!read_.count(n) && n != k && edit_distance(n, k) <= 2)
                    throw SceneError(ctx_.file, static_cast<int>(node.source().begin.line), key(n),
                                     fmt::format("unknown key (did you mean '{}'?)", k));
            }
        fail(k, "missing; expected " + expected);
    }
    double number(const std::string& k, std::optional<double> def, double lo, double hi,
                  bool lo_open = false, const char* unit = "") {
        mark(k);
        double v;
        if (!has(k)) {
            if (!def) missing(k, fmt::format("a number{}", unit_text(unit)));
            v = *def;
        } else {
            const toml::node* n = in_->get(k);
            if (auto d = n->value_exact<double>())
                v = *d;
            else if (auto i = n->value_exact<int64_t>())
                v = static_cast<double>(*i);
            else
                fail(k, fmt::format("expected a number{}, got {}", unit_text(unit), type_of(*n)));
        }
        if (!std::isfinite(v)) fail(k, fmt::format("expected a finite number, got {}", v));
        if (v < lo || v > hi || (lo_open && v == lo))
            fail(k, fmt::format("expected a value in {}{}, {}]{}, got {}", lo_open ? "(" : "[",
                                fmt_num(lo), fmt_num(hi), unit_text(unit), v));
        out_.insert_or_assign(k, v);
        return v;
    }
    std::optional<double> optional_number(const std::string& k, double lo, double hi,
                                          bool lo_open = false, const char* unit = "") {
        mark(k);
        if (!has(k)) return std::nullopt;
        return number(k, std::nullopt, lo, hi, lo_open, unit);
    }
    long integer(const std::string& k, std::optional<long> def, long lo, long hi) {
        mark(k);
        long v;
        if (!has(k)) {
            if (!def) missing(k, "an integer");
            v = *def;
        } else {
            const toml::node* n = in_->get(k);
            auto i = n->value_exact<int64_t>();
            if (!i) fail(k, fmt::format("expected an integer, got {}", type_of(*n)));
            v = static_cast<long>(*i);
        }
        if (v < lo || v > hi)
            fail(k, fmt::format("expected an integer in [{}, {}], got {}", lo, hi, v));
        out_.insert_or_assign(k, static_cast<int64_t>(v));
        return v;
    }
    bool boolean(const std::string& k, bool def) {
        mark(k);
        bool v = def;
        if (has(k)) {
            auto b = in_->get(k)->value_exact<bool>();
            if (!b) fail(k, fmt::format("expected true or false, got {}", type_of(*in_->get(k))));
            v = *b;
        }
        out_.insert_or_assign(k, v);
        return v;
    }
    std::string string(const std::string& k, std::optional<std::string> def) {
        mark(k);
        std::string v;
        if (!has(k)) {
            if (!def) missing(k, "a string");
            v = *def;
        } else {
            auto s = in_->get(k)->value_exact<std::string>();
            if (!s) fail(k, fmt::format("expected a string, got {}", type_of(*in_->get(k))));
            v = *s;
        }
        out_.insert_or_assign(k, v);
        return v;
    }
    /// A string from a fixed set of choices, mapped to an enum value.
    template <class E>
    E choice(const std::string& k, std::optional<std::string> def,
             const std::vector<std::pair<std::string, E>>& options) {
        const std::string v = string(k, def);
        std::vector<std::string> names;
        for (const auto& [name, value] : options) {
            if (name == v) return value;
            names.push_back(name);
        }
        fail(k,
             fmt::format("expected one of {}, got '{}'{}", join(names), v, suggestion(v, names)));
    }
    std::vector<double> numbers(const std::string& k, std::optional<std::vector<double>> def,
                                std::size_t min_len, std::size_t max_len) {
        return array<double>(k, std::move(def), min_len, max_len, "numbers", [&](const toml::node& e) {
            double x;
            if (auto d = e.value_exact<double>())
                x = *d;
            else if (auto i = e.value_exact<int64_t>())
                x = static_cast<double>(*i);
            else
                fail(k, fmt::format("expected an array of numbers, found {}", type_of(e)));
            if (!std::isfinite(x)) fail(k, "expected finite numbers");
            return x;
        });
    }
    /// A non-empty array of integers, each in [lo, hi].
    std::vector<long> integers(const std::string& k, std::optional<std::vector<long>> def, long lo,
                               long hi) {
        return array<long>(k, std::move(def), 1, std::size_t(-1), "integers", [&](const toml::node& e) {
            auto i = e.value_exact<int64_t>();
            if (!i) fail(k, fmt::format("expected an array of integers, found {}", type_of(e)));
            if (*i < lo || *i > hi)
                fail(k, fmt::format("expected integers in [{}, {}], got {}", lo, hi, *i));
            return static_cast<long>(*i);
        });
    }
    std::vector<std::string> strings(const std::string& k, std::vector<std::string> def) {
        mark(k);
        std::vector<std::string> v = def;
        if (has(k)) {
            v.clear();
            const toml::array* a = in_->get(k)->as_array();
            if (!a) fail(k, "expected an array of strings");
            for (const auto& e : *a) {
                auto s = e.value_exact<std::string>();
                if (!s) fail(k, fmt::format("expected an array of strings, found {}", type_of(e)));
                v.push_back(*s);
            }
        }
        toml::array arr;
        for (const auto& x : v)
            arr.push_back(x);
        out_.insert_or_assign(k, std::move(arr));
        return v;
    }
    /// An array of [t, f] pairs (a load's time table).
    std::vector<std::array<double, 2>> pairs(const std::string& k) {
        mark(k);
        std::vector<std::array<double, 2>> v;
        const toml::array* a = has(k) ? in_->get(k)->as_array() : nullptr;
        if (!a) fail(k, "missing; expected an array of [t, f] pairs");
        toml::array out;
        for (const auto& row : *a) {
            const toml::array* r = row.as_array();
            if (!r || r->size() != 2) fail(k, "expected every row to be a pair [t, f]");
            std::array<double, 2> p{};
            for (std::size_t i = 0; i < 2; ++i) {
                if (auto d = (*r)[i].value<double>())
                    p[i] = *d;
                else
                    fail(k, "expected numbers in every [t, f] pair");
                if (!std::isfinite(p[i])) fail(k, "expected finite numbers");
            }
            v.push_back(p);
            out.push_back(toml::array{p[0], p[1]});
        }
        out_.insert_or_assign(k, std::move(out));
        return v;
    }
    /// A sub-table (may be absent: then every key takes its default).
    Section table(const std::string& k) {
        mark(k);
        const toml::table* t = nullptr;
        if (has(k)) {
            t = in_->get(k)->as_table();
            if (!t) fail(k, fmt::format("expected a table, got {}", type_of(*in_->get(k))));
        }
        auto [it, _] = out_.insert_or_assign(k, toml::table{});
        return Section(ctx_, t, *it->second.as_table(), key(k));
    }
    /// An array of tables ([[load]]); calls fn(Section, index) for each element.
    template <class F>
    void each(const std::string& k, F&& fn) {
        mark(k);
        toml::array out_arr;
        if (has(k)) {
            const toml::array* a = in_->get(k)->as_array();
            if (!a) fail(k, "expected an array of tables ([[" + key(k) + "]])");
            for (std::size_t i = 0; i < a->size(); ++i) {
                const toml::table* t = (*a)[i].as_table();
                if (!t) fail(k, fmt::format("element {} is not a table", i));
                out_arr.push_back(toml::table{});
                Section s(ctx_, t, *out_arr.back().as_table(), fmt::format("{}[{}]", key(k), i));
                fn(s, i);
                s.finish();
            }
        }
        out_.insert_or_assign(k, std::move(out_arr));
    }
    /// Every key present but never read is an error, with the closest known key suggested.
    void finish() const {
        if (!in_) return;
        for (const auto& [k, node] : *in_) {
            const std::string name(k.str());
            if (!read_.count(name)) {
                std::vector<std::string> known(read_.begin(), read_.end());
                const std::string label = override_label(key(name));
                throw SceneError(ctx_.file,
                                 label.empty() ? static_cast<int>(node.source().begin.line) : 0,
                                 key(name),
                                 fmt::format("{}unknown key{}; known keys here: {}", label,
                                             suggestion(name, known), join(known)));
            }
        }
    }

private:
    /// An array of `what`: the default when the key is absent, else each element read by
    /// `element` (which fails on a wrong type or value); its length checked; written out.
    template <class T, class Element>
    std::vector<T> array(const std::string& k, std::optional<std::vector<T>> def,
                         std::size_t min_len, std::size_t max_len, const char* what,
                         Element&& element) {
        mark(k);
        std::vector<T> v;
        if (!has(k)) {
            if (!def) missing(k, fmt::format("an array of {}", what));
            v = std::move(*def);
        } else {
            const toml::array* a = in_->get(k)->as_array();
            if (!a)
                fail(k, fmt::format("expected an array of {}, got {}", what, type_of(*in_->get(k))));
            for (const auto& e : *a)
                v.push_back(element(e));
        }
        check_length(k, v.size(), min_len, max_len, what);
        toml::array arr;
        for (const T& x : v) {
            if constexpr (std::is_integral_v<T>)
                arr.push_back(static_cast<int64_t>(x));
            else
                arr.push_back(x);
        }
        out_.insert_or_assign(k, std::move(arr));
        return v;
    }
    void check_length(const std::string& k, std::size_t n, std::size_t min_len, std::size_t max_len,
                      const char* what) const {
        if (n >= min_len && n <= max_len) return;
        if (min_len == max_len) fail(k, fmt::format("expected {} {}, got {}", min_len, what, n));
        if (max_len == std::size_t(-1))
            fail(k, min_len == 1 ? fmt::format("expected a non-empty array of {}", what)
                                 : fmt::format("expected at least {} {}, got {}", min_len, what, n));
        fail(k, fmt::format("expected {} to {} {}, got {}", min_len, max_len, what, n));
    }
    /// Values set with --set are reported as such, without a file line.
    std::string override_label(const std::string& full_key) const {
        auto it = ctx_.overrides.find(full_key);
        return it == ctx_.overrides.end() ? "" : it->second + ": ";
    }
    void mark(const std::string& k) {
        read_.insert(k);
        ctx_.read_keys.insert(key(k));
    }
    static std::string unit_text(const char* unit) {
        return unit && *unit ? fmt::format(" ({})", unit) : "";
    }
    static std::string fmt_num(double v) {
        if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
        return fmt::format("{}", v);
    }
    static std::string type_of(const toml::node& n) {
        switch (n.type()) {
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::table:
            return "a table";
        default:
            return "a date/time";
        }
    }

    Context& ctx_;
    const toml::table* in_;
    toml::table& out_;
    std::string path_;
    std::set<std::string> read_;
};

/// A table of a scene owned by another program ([fem], or a subtable such as [fem.static]), read
/// with a Section of its own: its errors and defaults follow the scene's rules, and finish()
/// rejects the keys nobody read.
class OwnedTable {
public:
    /// path: "fem" or "fem.static"; an absent table reads as empty (every key its default).
    OwnedTable(const Scene& scene, const std::string& path);
    // The Section refers to this object's context and output table: not copied, not moved.
    OwnedTable(const OwnedTable&) = delete;
    OwnedTable& operator=(const OwnedTable&) = delete;
    Section& operator*() { return *section_; }
    Section* operator->() { return &*section_; }

private:
    std::shared_ptr<const SceneSource> source_; ///< keeps the table read alive
    Context ctx_;
    toml::table out_;
    std::optional<Section> section_;
};

} // namespace perisif::scene_reader
