// The argument checks of the mechanics formulas: a formula outside its domain throws.
#pragma once

#include <stdexcept>
#include <string>

namespace perisif::mechanics::detail {

inline void require(bool ok, const std::string& what) {
    if (!ok) throw std::domain_error("perisif::mechanics: " + what);
}

} // namespace perisif::mechanics::detail
