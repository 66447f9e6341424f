// ftforce/scenario_schema.hpp — every key a scenario file may hold, as data: the map it is in,
// what it takes, whether it is required, its default and what it means (as
// generate_parameter_library keeps a node's parameters). The reader checks each map of a file
// against these keys (unknown keys, "did you mean", the "valid keys" list in this order), and
// the reference tables of docs/scenario-format.md are these rows rendered (a test compares
// them), so the reader and its documentation cannot drift apart.
// Room: scenario reader (I/O layer, setup). Plain data; depends on nothing.
//
// Adding a key: one row here (in the order the docs and the "valid keys" message list it),
// the read in its section's function (src/scenario_*.cpp), the rendered row pasted into
// docs/scenario-format.md (the test prints it). docs/architecture.md lists the reader's files.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ftforce::scenario_schema {

/// One key of a scenario map.
struct Key {
  /// The map it is in, as a key path with list entries as `[]`: "" (the top level), "task",
  /// "robot" (the inline DH table or the URDF form, see `form`), "robot.joints[]",
  /// "simulation.hold".
  std::string_view map;
  /// The key itself.
  std::string_view name;
  /// What it takes (Markdown).
  std::string_view type;
  /// "yes", "no", or when (Markdown).
  std::string_view required;
  /// The value when absent (Markdown; empty: none, or the key is required).
  std::string_view default_value;
  /// What it means (Markdown).
  std::string_view meaning;
  /// For `robot`, the form the key belongs to: "inline" or "urdf"; else empty.
  std::string_view form = {};
};

/// Every key, map by map, in the order of the docs' tables.
[[nodiscard]] const std::vector<Key>& keys();

/// The keys of one map (and form), in schema order: what the reader accepts there.
[[nodiscard]] std::vector<std::string> keys_of(std::string_view map, std::string_view form = {});

/// The reference tables of docs/scenario-format.md.
enum class Table {
  Top,         ///< "Keys": the top level and the task, manipulator and human maps
  Robot,       ///< "`robot`": the inline DH table's and the URDF form's keys
  Joint,       ///< "Inline DH table": a joint row's keys
  Simulation,  ///< "`simulation`": the simulation map and its maps
};

/// A table as Markdown, one row per key: `| key | type | required | default | meaning |`,
/// its header and separator first, each line ending in '\n'.
[[nodiscard]] std::string markdown_table(Table table);

}  // namespace ftforce::scenario_schema
