// SPDX-License-Identifier: GPL-3.0-or-later
// The DataArrays of a VTK XML file, decoded from ascii or raw appended binary (header_type
// UInt64), for the tests of the .vtp and .vti writers.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <catch2/catch.hpp>

#include "io/io_test_support.hpp"
#include "io/xml_reader.hpp"

namespace io_test {

template <class T>
std::vector<T> decode(const test_xml::Element& array, const std::string& appended, const std::string& type) {
  REQUIRE(array.attribute("type") == type);
  if (array.attribute("format") == "ascii") {
    if constexpr (sizeof(T) <= 4 && !std::is_floating_point_v<T>) {
      std::vector<long long> wide = numbers<long long>(array.text);
      return std::vector<T>(wide.begin(), wide.end());
    } else {
      return numbers<T>(array.text);
    }
  }
  REQUIRE(array.attribute("format") == "appended");
  const std::size_t start = appended.find('_');
  REQUIRE(start != std::string::npos);
  const std::size_t at = start + 1 + std::stoull(array.attribute("offset"));
  std::uint64_t bytes = 0;
  REQUIRE(at + 8 <= appended.size());
  std::memcpy(&bytes, appended.data() + at, 8);
  REQUIRE(bytes % sizeof(T) == 0);
  REQUIRE(at + 8 + bytes <= appended.size());
  std::vector<T> out(bytes / sizeof(T));
  std::memcpy(out.data(), appended.data() + at + 8, bytes);
  return out;
}

inline const test_xml::Element& named(const test_xml::Element& parent, const std::string& name) {
  for (const test_xml::Element* a : parent.all("DataArray")) {
    if (a->attributes.count("Name") && a->attribute("Name") == name) return *a;
  }
  FAIL("no DataArray " << name);
  throw std::logic_error("unreachable");
}

}  // namespace io_test
