#pragma once
/// @file
/// The git revision the library was built from (`<sha>` or `<sha>-dirty`), for provenance.

namespace pdmls {
const char* git_version() noexcept;
}  // namespace pdmls
