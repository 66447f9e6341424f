// yaml_reader.cpp — see yaml_reader.hpp.
#include "yaml_reader.hpp"

#include "suggest.hpp"
#include "text.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <memory>
#include <cmath>
#include <sstream>

namespace ftforce::yaml {
namespace {

using detail::in_quotes;

int mark_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

const char* type_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "an empty value";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "?";
}

// ---- documents (the yaml-cpp workaround) ---------------------------------------------------

// Records where each document and its first node start; builds nothing.
class DocumentMarks final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    start = mark;
    first_node = mark;
    seen_node = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t, const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

  YAML::Mark start;       // the document's first token (its "---" if it has one)
  YAML::Mark first_node;  // its top node, where the old YAML::LoadAll nodes had their mark
  bool seen_node = false;

 private:
  void node(const YAML::Mark& mark) {
    if (!seen_node) first_node = mark;
    seen_node = true;
  }
};

struct DocumentCount {
  std::size_t documents = 0;
  int second_line = 0;    // 1-based line of the second document's top node, 0 unknown
  bool stuck = false;     // yaml-cpp stopped making progress (see count_documents)
  YAML::Mark stuck_at;
};

// How many documents the text holds, parsed without building nodes. Not YAML::LoadAll:
// yaml-cpp 0.7 (Debian 12) loops there forever on a stray ',' outside a flow collection
// (jbeder/yaml-cpp#1040): HandleNextDocument reports a null document without consuming the
// token, again and again. A document that starts where the previous one started consumed
// nothing, so the parser is stuck; every other document moves on, so the count is finite.
DocumentCount count_documents(const std::string& text) {
  DocumentCount count;
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentMarks marks;
  std::optional<int> previous_start;
  while (parser.HandleNextDocument(marks)) {
    if (previous_start && marks.start.pos == *previous_start) {
      count.stuck = true;
      count.stuck_at = marks.start;
      return count;
    }
    previous_start = marks.start.pos;
    if (++count.documents == 2) count.second_line = marks.first_node.line >= 0 ? marks.first_node.line + 1 : 0;
  }
  return count;
}

}  // namespace

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return in_quotes(node.Scalar());
  return type_name(node);
}

bool is_string_scalar(const YAML::Node& node) {
  return node.IsScalar() && (node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str");
}

bool is_word(const Item& item, const char* word) {
  return item.node.IsScalar() && !is_string_scalar(item.node) && item.node.Scalar() == word;
}

Item Reader::load(const std::string& text) const {
  const auto malformed = [this](const YAML::Mark& mark, const std::string& what) {
    std::string problem = "malformed YAML: " + what;
    if (mark.column >= 0) problem += " (column " + std::to_string(mark.column + 1) + ")";
    fail(mark.line >= 0 ? mark.line + 1 : 0, "", problem);
  };
  DocumentCount count;
  YAML::Node document;
  try {
    count = count_documents(text);
    if (count.stuck) {
      const auto at = static_cast<std::size_t>(count.stuck_at.pos);
      malformed(count.stuck_at, at < text.size() ? "unexpected " + in_quotes(text.substr(at, 1)) : "unexpected text");
    }
    if (count.documents > 1) {
      fail(count.second_line, "", "the file holds " + std::to_string(count.documents) +
                                      " YAML documents (---); a scenario is exactly one");
    }
    if (count.documents == 1) document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    malformed(e.mark, e.msg);
  }
  Item root;
  root.node = document;
  root.line = root.key_line = document.IsNull() ? 0 : mark_line(document);
  return root;
}

// ---- errors ----------------------------------------------------------------------------------

void Reader::fail(int line, const std::string& key, const std::string& problem) const {
  throw ScenarioError(source_, line, key, problem);
}

void Reader::fail(const Item& item, const std::string& problem) const { fail(item.line, item.path, problem); }

// ---- structure -------------------------------------------------------------------------------

void Reader::expect_map(const Item& item, const std::string& what) const {
  if (!item.node.IsMap()) fail(item, "expected " + what + ", got " + describe(item.node));
}

void Reader::check_keys(const Item& map, const std::vector<std::string>& allowed) const {
  std::vector<std::string> seen;
  for (const auto& entry : map.node) {
    const YAML::Node key = entry.first;
    if (!key.IsScalar()) {
      fail(mark_line(key), map.path, "a key must be a plain name, got " + std::string(type_name(key)));
    }
    const std::string name = key.Scalar();
    const std::string path = map.path.empty() ? name : map.path + "." + name;
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      const std::string near = detail::nearest(name, allowed);
      const std::string hint = near.empty() ? "(valid keys" + std::string(map.path.empty() ? "" : " under " + map.path) +
                                                  ": " + detail::join(allowed) + ")"
                                            : "(did you mean " + in_quotes(near) + "?)";
      fail(mark_line(key), path, "unknown key " + in_quotes(path) + " " + hint);
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      fail(mark_line(key), path, "key " + in_quotes(path) + " is given twice");
    }
    seen.push_back(name);
  }
}

std::optional<Item> Reader::find(const Item& map, const std::string& name) const {
  for (const auto& entry : map.node) {
    const YAML::Node key = entry.first;
    if (key.IsScalar() && key.Scalar() == name) {
      Item item;
      item.node = entry.second;
      item.path = map.path.empty() ? key.Scalar() : map.path + "." + key.Scalar();
      item.key_line = mark_line(key);
      // A null value's mark points past the key (often at the next line): use the key's line.
      item.line = (item.node.IsNull() || mark_line(item.node) == 0) ? item.key_line : mark_line(item.node);
      return item;
    }
  }
  return std::nullopt;
}

Item Reader::require(const Item& map, const std::string& name, const std::string& hint) const {
  std::optional<Item> item = find(map, name);
  if (!item) {
    const std::string path = map.path.empty() ? name : map.path + "." + name;
    fail(map.key_line, path, "missing required key" + (hint.empty() ? std::string{} : " (" + hint + ")"));
  }
  return *item;
}

std::vector<Item> Reader::list(const Item& item, const std::string& what) const {
  if (!item.node.IsSequence()) fail(item, "expected " + what + ", got " + describe(item.node));
  std::vector<Item> out;
  std::size_t index = 0;
  for (auto it = item.node.begin(); it != item.node.end(); ++it, ++index) {
    Item element;
    element.node = static_cast<const YAML::Node&>(*it);
    element.path = item.path + "[" + std::to_string(index) + "]";
    element.line = mark_line(*it) > 0 && !it->IsNull() ? mark_line(*it) : item.line;
    element.key_line = element.line;
    out.push_back(element);
  }
  return out;
}

// ---- scalars ---------------------------------------------------------------------------------

std::string Reader::text(const Item& item, const std::string& what) const {
  if (!item.node.IsScalar() || item.node.Scalar().empty()) {
    fail(item, "expected " + what + ", got " + describe(item.node));
  }
  return item.node.Scalar();
}

std::string Reader::word(const Item& item, const std::string& what, const std::vector<std::string>& valid) const {
  const std::string value = text(item, what);
  if (std::find(valid.begin(), valid.end(), value) == valid.end()) {
    fail(item, "unknown " + what + " " + in_quotes(value) + " " + detail::choices_hint(value, valid));
  }
  return value;
}

bool Reader::boolean(const Item& item) const {
  if (is_string_scalar(item.node)) fail(item, "expected true or false, got the quoted string " + in_quotes(item.node.Scalar()));
  if (!item.node.IsScalar()) fail(item, "expected true or false, got " + describe(item.node));
  bool value = false;
  if (!YAML::convert<bool>::decode(item.node, value)) {
    fail(item, "expected true or false, got " + describe(item.node));
  }
  return value;
}

double Reader::number(const Item& item, AllowedInfinity allowed) {
  if (!item.node.IsScalar()) fail(item, "expected a number, got " + describe(item.node));
  if (is_string_scalar(item.node)) {
    fail(item, "expected a number, got the quoted string " + in_quotes(item.node.Scalar()));
  }
  // The same reader as the command line's (ftforce/number.hpp).
  const NumberText read = read_number(item.node.Scalar());
  if (!read.ok) {
    if (read.error == NumberError::NotANumber) fail(item, "expected a number, got " + describe(item.node));
    fail(item, in_quotes(item.node.Scalar()) + " " + read.problem);
  }
  const double value = read.value;
  if (std::isfinite(value) && std::abs(value) > largest_.magnitude) {
    largest_ = {std::abs(value), item.path, item.line, detail::shortened(item.node.Scalar())};
  }
  const std::string problem = finite_problem(value, allowed);
  if (!problem.empty()) fail(item, problem);
  return value;
}

std::vector<double> Reader::numbers(const Item& item, std::size_t size, const std::string& why,
                                    AllowedInfinity allowed) {
  const std::vector<Item> items = list(item, "a list of " + std::to_string(size) + " numbers");
  if (items.size() != size) {
    fail(item, "needs " + std::to_string(size) + " value" + (size == 1 ? "" : "s") + " (" + why + "), got " +
                   std::to_string(items.size()));
  }
  std::vector<double> out;
  for (const Item& element : items) out.push_back(number(element, allowed));
  return out;
}

// ---- limits -----------------------------------------------------------------------------------

limits::Shape LimitItem::shape() {
  const YAML::Node& node = item_.node;
  if (is_word(item_, "none")) return limits::Shape::NoneWord;
  if (node.IsScalar()) {
    // A number, or text meant as one (quoted, out of range: number() says why); any other
    // word is not a limit, and fail_shape lists what is.
    const bool number_like = is_string_scalar(node) || read_number(node.Scalar()).error != NumberError::NotANumber;
    return number_like ? limits::Shape::Number : limits::Shape::Other;
  }
  if (node.IsSequence()) return limits::Shape::List;
  if (node.IsMap()) return limits::Shape::Map;
  return limits::Shape::Other;
}

void LimitItem::check_sides() { reader_.check_keys(item_, {"min", "max"}); }

std::unique_ptr<limits::Value> LimitItem::side(bool max, const std::string& hint) {
  return std::make_unique<LimitItem>(reader_, reader_.require(item_, max ? "max" : "min", hint), expected_);
}

double LimitItem::number(AllowedInfinity allowed) { return reader_.number(item_, allowed); }

std::vector<double> LimitItem::numbers(std::size_t size, const std::string& why, AllowedInfinity allowed) {
  return reader_.numbers(item_, size, why, allowed);
}

void LimitItem::fail(const std::string& problem) { reader_.fail(item_, problem); }

void LimitItem::fail_entry(std::size_t index, const std::string& problem) {
  reader_.fail(reader_.list(item_, "").at(index), problem);
}

void LimitItem::fail_shape() { reader_.fail(item_, expected_ + describe(item_.node)); }

}  // namespace ftforce::yaml
