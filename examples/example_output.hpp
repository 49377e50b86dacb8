// SPDX-License-Identifier: GPL-3.0-or-later
// Output helpers shared by the example programs: the output directory and CSV files.
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace examples {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

/// The output directory `dir`, created if missing (after the command line was parsed).
inline std::filesystem::path output_directory(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  return dir;
}

/// Opens dir/name for writing, or throws std::runtime_error naming the path.
inline File open_output(const std::filesystem::path& dir, const std::string& name) {
  const std::string path = (dir / name).string();
  File file(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!file) throw std::runtime_error("cannot write " + path);
  return file;
}

}  // namespace examples
