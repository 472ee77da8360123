#include "pdmls/io/output_files.hpp"

#include <fstream>
#include <system_error>

#include <unistd.h>

#include "pdmls/core/error.hpp"

namespace pdmls {
namespace {

std::filesystem::path temporary_for(const std::filesystem::path& path) {
  return path.parent_path() / (".tmp." + std::to_string(::getpid()) + "." + path.filename().string());
}

void write_whole(const std::filesystem::path& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (out) out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
    fail_input("cannot write '{}'", path.string());
  }
}

void make_directories(const std::filesystem::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) fail_input("cannot create directory '{}': {}", dir.string(), ec.message());
}

}  // namespace

void OutputFiles::add(const std::string& name, std::string content) {
  require(!name.empty() && name.find('/') == std::string::npos, "OutputFiles: bad file name '{}'", name);
  for (auto& [n, c] : files_)
    if (n == name) {
      c = std::move(content);
      return;
    }
  files_.emplace_back(name, std::move(content));
}

std::vector<std::filesystem::path> OutputFiles::commit() const {
  make_directories(directory_);
  std::vector<std::filesystem::path> temporaries, finals;
  try {
    for (const auto& [name, content] : files_) {
      finals.push_back(directory_ / name);
      temporaries.push_back(temporary_for(finals.back()));
      write_whole(temporaries.back(), content);
    }
  } catch (...) {
    std::error_code ignored;
    for (const auto& t : temporaries) std::filesystem::remove(t, ignored);
    throw;
  }
  for (std::size_t k = 0; k < finals.size(); ++k) {
    std::error_code ec;
    std::filesystem::rename(temporaries[k], finals[k], ec);
    if (ec) fail_input("cannot rename '{}' to '{}': {}", temporaries[k].string(), finals[k].string(), ec.message());
  }
  return finals;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  make_directories(path.parent_path());
  const auto tmp = temporary_for(path);
  write_whole(tmp, content);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    fail_input("cannot rename '{}' to '{}'", tmp.string(), path.string());
  }
}

}  // namespace pdmls
