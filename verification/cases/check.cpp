#include "verification/cases/check.hpp"

#include <fmt/format.h>

namespace perisif::verification {

const char* kind_name(CheckKind k) {
    switch (k) {
    case CheckKind::Computed:
        return "computed";
    case CheckKind::Paper:
        return "paper";
    case CheckKind::Consistency:
        return "consistency";
    case CheckKind::Info:
        return "info";
    }
    return "?";
}

namespace {

Check head(const What& w, double value, Reference ref, Tolerance tol) {
    Check c;
    c.id = w.id;
    c.name = w.name;
    c.kind = w.kind;
    c.run = w.run;
    c.value = value;
    c.reference = std::move(ref);
    c.tolerance = std::move(tol);
    return c;
}

} // namespace

Check relative(const What& w, double value, const Reference& ref, double fraction,
               std::string basis) {
    Check c = head(w, value, ref, {Tolerance::Kind::Relative, fraction, NAN, std::move(basis)});
    c.pass = std::isfinite(value) && std::isfinite(ref.value) &&
             std::abs(value - ref.value) <= fraction * std::abs(ref.value);
    return c;
}

Check band(const What& w, double value, double lo, double hi, std::string source,
           std::string basis) {
    Check c = head(w, value, {0.5 * (lo + hi), std::move(source)},
                   {Tolerance::Kind::Band, lo, hi, std::move(basis)});
    c.pass = std::isfinite(value) && value >= lo && value <= hi;
    return c;
}

Check at_most(const What& w, double value, double bound, std::string source, std::string basis) {
    Check c = head(w, value, {bound, std::move(source)},
                   {Tolerance::Kind::AtMost, NAN, bound, std::move(basis)});
    c.pass = std::isfinite(value) && value <= bound;
    return c;
}

Check at_least(const What& w, double value, double bound, std::string source, std::string basis) {
    Check c = head(w, value, {bound, std::move(source)},
                   {Tolerance::Kind::AtLeast, bound, NAN, std::move(basis)});
    c.pass = std::isfinite(value) && value >= bound;
    return c;
}

Check report_only(const What& w, double value, std::string source, std::string why) {
    What info = w;
    info.kind = CheckKind::Info;
    Check c = head(info, value, {NAN, std::move(source)},
                   {Tolerance::Kind::None, NAN, NAN, std::move(why)});
    c.pass = false;
    return c;
}

Check missing(const What& w, const std::string& run) {
    What m = w;
    if (m.kind == CheckKind::Info) m.kind = CheckKind::Consistency; // a missing run always fails
    m.run = run;
    Check c = head(m, NAN, {NAN, "run " + run}, {Tolerance::Kind::None, NAN, NAN, "the run did not complete"});
    c.pass = false;
    c.note = "run missing or failed";
    return c;
}

namespace {

nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

const char* tolerance_kind(Tolerance::Kind k) {
    switch (k) {
    case Tolerance::Kind::Relative:
        return "relative";
    case Tolerance::Kind::Band:
        return "band";
    case Tolerance::Kind::AtMost:
        return "upper";
    case Tolerance::Kind::AtLeast:
        return "lower";
    case Tolerance::Kind::None:
        return "report";
    }
    return "?";
}

} // namespace

nlohmann::json to_json(const Check& c) {
    nlohmann::json alts = nlohmann::json::array();
    for (const auto& a : c.alternatives)
        alts.push_back({{"definition", a.definition}, {"value", number(a.value)}});
    return {{"id", c.id},
            {"name", c.name},
            {"case", c.case_name},
            {"kind", kind_name(c.kind)},
            {"value", number(c.value)},
            {"reference", number(c.reference.value)},
            {"reference_source", c.reference.source},
            {"tolerance_kind", tolerance_kind(c.tolerance.kind)},
            {"tolerance_lo", number(c.tolerance.lo)},
            {"tolerance_hi", number(c.tolerance.hi)},
            {"tolerance_basis", c.tolerance.basis},
            {"resolution", c.resolution},
            {"verdict", c.verdict()},
            {"pass", c.counted() ? nlohmann::json(c.pass) : nlohmann::json(nullptr)},
            {"run_dir", c.run.empty() ? "" : "runs/" + c.run},
            {"figure", c.figure},
            {"note", c.note},
            {"alternatives", alts}};
}

} // namespace perisif::verification
