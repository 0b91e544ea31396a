#pragma once
// states.csv of `phase run`, from the rows written while it ran (run_command.cpp).
#include <cstddef>
#include <filesystem>

#include "atomic_file.hpp"

namespace phase::cli {

/// states.csv from the rows written to `body`: the header names as many columns as the
/// largest state had, and shorter rows (fewer particles alive then) end in empty fields.
void assembleStates(AtomicFile& states, const std::filesystem::path& body, std::size_t columns);

}  // namespace phase::cli
