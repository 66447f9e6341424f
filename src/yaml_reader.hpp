// src/yaml_reader.hpp — private to the library: reading a YAML document the way every
// scenario message needs it. Items that know their key path and line, maps whose keys are
// checked (unknown keys with "did you mean", duplicates), lists, numbers (the CLI's reader,
// ftforce/number.hpp), words from a fixed vocabulary, booleans, text; every problem a
// ScenarioError "<source>:<line>: <key path>: <problem>". The yaml-cpp workarounds live here
// and nowhere else. Knows nothing of robots, tasks or faults: the sections (scenario_*.cpp)
// say what the keys mean.
// Room: scenario reader (I/O layer, setup). May touch yaml-cpp, number, text, suggest.
#pragma once

#include "ftforce/limits.hpp"
#include "ftforce/number.hpp"
#include "ftforce/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace ftforce::yaml {

/// A YAML node with where it came from: its key path and line (1-based, 0 unknown).
struct Item {
  YAML::Node node;
  std::string path;  ///< "human.limit[1]"; empty for the document's top
  int line = 0;      ///< the value's own line (where its text starts)
  int key_line = 0;  ///< the line of the key that introduced it (maps), else == line
};

/// What a node is, for "expected X, got Y": 'text' for a scalar, else "a map", "a list", ...
[[nodiscard]] std::string describe(const YAML::Node& node);

/// Quoted ('5', "5") or explicitly tagged !!str scalars are strings, never numbers or words.
[[nodiscard]] bool is_string_scalar(const YAML::Node& node);

/// True for the plain (unquoted) scalar `word`: how `none` and `all` are recognised.
[[nodiscard]] bool is_word(const Item& item, const char* word);

/// The problem and the items of one scenario text. Reading is const but for one record:
/// the number of largest magnitude read so far (named when the state overflows).
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[nodiscard]] const std::string& source() const noexcept { return source_; }

  /// Parses the text as at most one YAML document and returns its top item (path empty,
  /// `line` where its node starts; a null node for an empty text). Throws for malformed YAML
  /// (yaml-cpp's message and column) and for more than one document.
  [[nodiscard]] Item load(const std::string& text) const;

  // ---- errors -----------------------------------------------------------------------------
  [[noreturn]] void fail(int line, const std::string& key, const std::string& problem) const;
  [[noreturn]] void fail(const Item& item, const std::string& problem) const;

  // ---- structure --------------------------------------------------------------------------
  void expect_map(const Item& item, const std::string& what) const;
  /// Checks a map's keys: plain names, no duplicates, each one of `allowed` (in this order
  /// in the "valid keys" list of the message).
  void check_keys(const Item& map, const std::vector<std::string>& allowed) const;
  [[nodiscard]] std::optional<Item> find(const Item& map, const std::string& name) const;
  /// The key's item, or "missing required key (hint)" at the map's key line.
  [[nodiscard]] Item require(const Item& map, const std::string& name, const std::string& hint) const;
  /// A list's entries; "expected <what>, got ..." for anything else.
  [[nodiscard]] std::vector<Item> list(const Item& item, const std::string& what) const;

  // ---- scalars ----------------------------------------------------------------------------
  /// A non-empty scalar.
  [[nodiscard]] std::string text(const Item& item, const std::string& what) const;
  /// A word from a fixed vocabulary: "unknown <what> 'x' (did you mean 'y'?)".
  [[nodiscard]] std::string word(const Item& item, const std::string& what,
                                 const std::vector<std::string>& valid) const;
  [[nodiscard]] bool boolean(const Item& item) const;
  /// A number (never a quoted string), finite unless `allowed` lets one infinity through.
  double number(const Item& item, AllowedInfinity allowed = AllowedInfinity::None);
  /// A list of exactly `size` numbers; `why` says where the size comes from.
  std::vector<double> numbers(const Item& item, std::size_t size, const std::string& why,
                              AllowedInfinity allowed = AllowedInfinity::None);

  /// The finite number of largest magnitude read so far, where it is.
  [[nodiscard]] const Scenario::Largest& largest() const noexcept { return largest_; }

 private:
  std::string source_;
  Scenario::Largest largest_;
};

/// A limit written in YAML, as limits::read asks for it. `expected` begins the message for a
/// shape this place does not take ("expected ..., got "); describe() ends it.
class LimitItem final : public limits::Value {
 public:
  LimitItem(Reader& reader, Item item, std::string expected)
      : reader_(reader), item_(std::move(item)), expected_(std::move(expected)) {}
  limits::Shape shape() override;
  void check_sides() override;
  std::unique_ptr<limits::Value> side(bool max, const std::string& hint) override;
  double number(AllowedInfinity allowed) override;
  std::vector<double> numbers(std::size_t size, const std::string& why, AllowedInfinity allowed) override;
  [[noreturn]] void fail(const std::string& problem) override;
  [[noreturn]] void fail_entry(std::size_t index, const std::string& problem) override;
  [[noreturn]] void fail_shape() override;

 private:
  Reader& reader_;
  Item item_;
  std::string expected_;
};

}  // namespace ftforce::yaml
