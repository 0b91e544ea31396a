#pragma once
/// \file
/// Numbers in messages, printed as the user gave them: the shortest text that reads back as the
/// same double (-1e-09, 0.001, 2.5), never a fixed six decimals.

#include <string>

namespace phase {

/// The shortest decimal text that reads back as `value` ("inf", "-inf", "nan" for those).
std::string formatNumber(double value);

}  // namespace phase
