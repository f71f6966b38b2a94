#pragma once

// A value per 16-bit depth, as a table: a look-up instead of a division per pixel.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace halfdr {

// entry(key, z) for every depth z in mm (z = 0: 0), kept per thread for the last two keys
// (a rig's two sides, say). Each call site's `Entry` type has its own tables.
template <typename Entry>
const float* DepthTable(double key, Entry entry) {
  struct Table {
    double key = 0;
    std::vector<float> values;
  };
  thread_local std::array<Table, 2> tables;
  thread_local std::size_t next = 0;
  for (const Table& t : tables) {
    if (!t.values.empty() && t.key == key) return t.values.data();
  }
  Table& t = tables[next];
  next = (next + 1) % tables.size();
  t.key = key;
  t.values.assign(65536, 0.0f);
  for (std::size_t z = 1; z < t.values.size(); ++z) t.values[z] = entry(key, static_cast<std::uint16_t>(z));
  return t.values.data();
}

}  // namespace halfdr
