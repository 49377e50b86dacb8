// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
#pragma once

// Opening and checking files, and locale-free number text, for the writers and readers of io/.

#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ios>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "grainpack/detail/validate.hpp"

namespace grainpack::detail {

[[noreturn]] inline void throw_file_error(std::string_view where, const std::filesystem::path& path,
                                          std::string_view what) {
  std::string message;
  message.append(where).append(": '").append(path.string()).append("': ").append(what);
  throw std::runtime_error(message);
}

/// An output file stream, or std::runtime_error naming the path and the system's reason.
inline std::ofstream open_output(std::string_view where, const std::filesystem::path& path,
                                 bool binary = false) {
  errno = 0;
  std::ofstream out(path, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                                 : std::ios::out | std::ios::trunc);
  if (!out) {
    const int error = errno;
    throw_file_error(where, path, std::string("cannot open for writing") +
                                      (error != 0 ? std::string(": ") + std::strerror(error) : ""));
  }
  return out;
}

/// Flushes and closes `out`; std::runtime_error if any write failed (disk full, ...).
inline void close_output(std::string_view where, const std::filesystem::path& path, std::ofstream& out) {
  out.flush();
  const bool good = static_cast<bool>(out);
  out.close();
  if (!good || out.fail()) throw_file_error(where, path, "writing failed");
}

/// An input file stream, or std::runtime_error naming the path.
inline std::ifstream open_input(std::string_view where, const std::filesystem::path& path,
                                bool binary = false) {
  errno = 0;
  std::ifstream in(path, binary ? std::ios::in | std::ios::binary : std::ios::in);
  if (!in) {
    const int error = errno;
    throw_file_error(where, path, std::string("cannot open for reading") +
                                      (error != 0 ? std::string(": ") + std::strerror(error) : ""));
  }
  return in;
}

/// The whole content of a file.
inline std::string read_file(std::string_view where, const std::filesystem::path& path, bool binary) {
  std::ifstream in = open_input(where, path, binary);
  std::string content;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    content.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw_file_error(where, path, "reading failed");
  return content;
}

/// Appends the shortest text that reads back as exactly `value` (std::to_chars: no locale).
inline void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}
inline void append_number(std::string& out, long long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}
inline void append_number(std::string& out, std::size_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}
inline void append_number(std::string& out, int value) { append_number(out, static_cast<long long>(value)); }

/// The next line of `content` from `begin` (which moves past it), without its '\n' and a
/// trailing '\r'; `number` counts the lines read. False at the end of the content.
inline bool next_line(std::string_view content, std::size_t& begin, std::string_view& line, std::size_t& number) {
  if (begin >= content.size()) return false;
  std::size_t end = content.find('\n', begin);
  if (end == std::string_view::npos) end = content.size();
  line = content.substr(begin, end - begin);
  begin = end + 1;
  ++number;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return true;
}

/// Parses all of `text` as a number; false if anything is left over or it does not parse.
template <class T>
bool parse_number(std::string_view text, T& value) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

/// Escapes the five XML special characters.
inline std::string xml_escaped(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace grainpack::detail
