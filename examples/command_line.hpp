// SPDX-License-Identifier: GPL-3.0-or-later
// grainpack: realistic particle shapes and dense random packing for concrete technology.
// The examples' command line: options --name value and flags, --help, errors that name the
// option. Kept apart from packing_example.hpp so the table and figure programs stay light.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace examples {

// ---- text ---------------------------------------------------------------------------------

/// printf into a std::string.
template <class... Args>
std::string format(const char* pattern, Args... args) {
  const int size = std::snprintf(nullptr, 0, pattern, args...);
  std::string text(static_cast<std::size_t>(std::max(size, 0)) + 1, '\0');
  std::snprintf(text.data(), text.size(), pattern, args...);
  text.pop_back();
  return text;
}

// ---- command line -------------------------------------------------------------------------

/// Options of the form --name value and flags --name; --help prints them with their defaults.
class CommandLine {
 public:
  CommandLine(std::string program, std::string description)
      : program_(std::move(program)), description_(std::move(description)) {}

  void option(std::string name, std::size_t& value, std::string help) {
    add(std::move(name), std::move(help), std::to_string(value), true, [&value, this](const std::string& text) {
      value = static_cast<std::size_t>(to_number(text, false));
    });
  }
  void option(std::string name, unsigned long long& value, std::string help) {
    add(std::move(name), std::move(help), std::to_string(value), true, [&value, this](const std::string& text) {
      value = static_cast<unsigned long long>(to_number(text, false));
    });
  }
  void option(std::string name, double& value, std::string help) {
    add(std::move(name), std::move(help), format("%g", value), true,
        [&value, this](const std::string& text) { value = to_number(text, true); });
  }
  void option(std::string name, std::filesystem::path& value, std::string help) {
    add(std::move(name), std::move(help), value.string(), true,
        [&value](const std::string& text) { value = text; });
  }
  void flag(std::string name, bool& value, std::string help) {
    add(std::move(name), std::move(help), "", false, [&value](const std::string&) { value = true; });
  }

  /// Parses argv; returns false if --help was asked (the help is then printed). Throws
  /// std::invalid_argument naming an unknown option, a missing or a malformed value.
  bool parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help" || arg == "-h") {
        print_help();
        return false;
      }
      Entry* entry = find(arg);
      if (!entry) throw std::invalid_argument("unknown option '" + arg + "' (see --help)");
      current_ = arg;
      if (entry->takes_value) {
        if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value (see --help)");
        entry->set(argv[++i]);
      } else {
        entry->set("");
      }
      entry->given = true;
    }
    return true;
  }

  /// parse() for main(): nothing to continue, else the exit code (0 after --help; 2 after a bad
  /// command line, whose message goes to stderr). Nothing is created before this returns.
  std::optional<int> parse_or_exit(int argc, char** argv) {
    try {
      return parse(argc, argv) ? std::nullopt : std::optional<int>(0);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "%s: %s\n", program_.c_str(), e.what());
      return 2;
    }
  }

  /// Whether option `name` was on the command line.
  bool given(std::string_view name) const {
    for (const Entry& e : entries_) {
      if (e.name == name) return e.given;
    }
    return false;
  }

  void print_help() const {
    std::printf("%s: %s\n\nOptions:\n", program_.c_str(), description_.c_str());
    for (const Entry& e : entries_) {
      std::string left = "  " + e.name + (e.takes_value ? " VALUE" : "");
      if (left.size() < 22) left.resize(22, ' ');
      std::printf("%s %s%s\n", left.c_str(), e.help.c_str(),
                  e.takes_value ? (" (default " + e.default_text + ")").c_str() : "");
    }
    std::printf("  --help               this text\n");
  }

 private:
  struct Entry {
    std::string name, help, default_text;
    bool takes_value;
    std::function<void(const std::string&)> set;
    bool given = false;
  };
  void add(std::string name, std::string help, std::string default_text, bool takes_value,
           std::function<void(const std::string&)> set) {
    entries_.push_back({std::move(name), std::move(help), std::move(default_text), takes_value, std::move(set)});
  }
  Entry* find(const std::string& name) {
    for (Entry& e : entries_) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  double to_number(const std::string& text, bool real) const {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = real ? std::stod(text, &used) : static_cast<double>(std::stoull(text, &used));
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || text.empty() || !std::isfinite(value) || (!real && text[0] == '-')) {
      throw std::invalid_argument(current_ + ": '" + text + "' is not " +
                                  (real ? "a number" : "a non-negative integer"));
    }
    return value;
  }

  std::string program_, description_, current_;
  std::vector<Entry> entries_;
};

}  // namespace examples
