#pragma once
// One verdict of a campaign: a measured value, its reference and where that comes from, the
// tolerance and where that comes from, and what kind of evidence the verdict is
// (docs/verification.md, "Checks"). Built only through the typed constructors below, so that a
// check's pass rule and its stated tolerance cannot disagree.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace perisif::verification {

/// What a verdict rests on.
enum class CheckKind {
    Computed,    ///< a computed reference of the same scene: deal.II, an analytical solution, LEFM
    Paper,       ///< a number or finding of the paper: its own PD result at its own resolution
    Consistency, ///< the method against itself: path independence, convergence, model equivalence
    Info         ///< reported only (no honest way to fail): shown as INFO, never counted as PASS
};
const char* kind_name(CheckKind k);

struct Tolerance {
    enum class Kind { Relative, Band, AtMost, AtLeast, None } kind = Kind::None;
    double lo = NAN, hi = NAN; ///< Relative: |v/ref − 1| ≤ lo; Band: [lo, hi]; AtMost: ≤ hi; AtLeast: ≥ lo
    std::string basis;         ///< where the number comes from (a measurement, a bound, a source)
};

/// What is checked: `id` is local to the case (the campaign prefixes "<case>."), stable across
/// label edits, and the key of verification/known_shortfalls.toml.
struct What {
    What(std::string id_, std::string name_, CheckKind kind_, std::string run_ = {})
        : id(std::move(id_)), name(std::move(name_)), kind(kind_), run(std::move(run_)) {}
    std::string id, name;
    CheckKind kind;
    std::string run; ///< the run directory the value comes from ("" if several)
};

struct Reference {
    double value = NAN;
    std::string source;
};

struct Check {
    std::string id, case_name, name;
    CheckKind kind = CheckKind::Info;
    double value = NAN;
    Reference reference;
    Tolerance tolerance;
    std::string resolution; ///< the model and resolution the value holds at
    bool pass = false;      ///< never read for Info
    std::string run, figure, note;
    bool primary = false; ///< its relative error is the run's error in the cost chart
    /// An earlier definition of the same quantity and its value on the same runs, shown beside.
    struct Alternative {
        std::string definition;
        double value = NAN;
    };
    std::vector<Alternative> alternatives;

    bool counted() const { return kind != CheckKind::Info; }
    std::string verdict() const { return !counted() ? "INFO" : pass ? "PASS" : "FAIL"; }
};

/// |value/reference − 1| ≤ fraction.
Check relative(const What& w, double value, const Reference& ref, double fraction,
               std::string basis);
/// lo ≤ value ≤ hi; `source` names where the band's centre comes from.
Check band(const What& w, double value, double lo, double hi, std::string source,
           std::string basis);
/// value ≤ bound.
Check at_most(const What& w, double value, double bound, std::string source, std::string basis);
/// value ≥ bound.
Check at_least(const What& w, double value, double bound, std::string source, std::string basis);
/// Reported without a verdict: `why` says why it cannot be a check.
Check report_only(const What& w, double value, std::string source, std::string why);
/// A failing check for a run that is missing or failed, so that nothing passes silently.
Check missing(const What& w, const std::string& run);

nlohmann::json to_json(const Check& c);

} // namespace perisif::verification
