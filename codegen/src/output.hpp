// Writer: deterministic files into a temporary directory renamed into place; and --check.
#pragma once

#include <string>
#include <vector>

#include "emit.hpp"

namespace keel::codegen {

/// Writes `files` to `dir` atomically enough: a sibling temporary directory is filled, then
/// renamed to `dir` (a previous `dir` is moved aside and removed). Throws Refusal on I/O errors.
void writeAll(const std::string& dir, const std::vector<GeneratedFile>& files);

/// Compares `files` with `dir`. Returns "" when identical, else a message naming the first
/// differing file and line.
std::string checkAll(const std::string& dir, const std::vector<GeneratedFile>& files);

}  // namespace keel::codegen
