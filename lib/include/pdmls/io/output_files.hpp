#pragma once
/// @file
/// A set of output files written whole or not at all.

#include <filesystem>
#include <string>
#include <vector>

namespace pdmls {

/// Collects file contents in memory; `commit()` creates the directory, writes every file to
/// a temporary name and then renames them all, so a failure never leaves a partial or
/// corrupted file, and nothing at all exists before a run has succeeded.
class OutputFiles {
 public:
  explicit OutputFiles(std::filesystem::path directory) : directory_(std::move(directory)) {}

  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return directory_; }
  /// Adds (or replaces) a file `name` inside the directory.
  void add(const std::string& name, std::string content);
  /// Writes everything; throws Error(input) naming the path on an I/O failure.
  /// Returns the paths written.
  std::vector<std::filesystem::path> commit() const;

 private:
  std::filesystem::path directory_;
  std::vector<std::pair<std::string, std::string>> files_;
};

/// Writes one file whole or not at all (temporary + rename); creates parent directories.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace pdmls
