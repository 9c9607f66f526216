#pragma once
// INTERNAL to src/scene. Typed, located access to a JSON document: every
// getter checks the JSON type and range and throws SceneError naming the
// file, line, column and JSON pointer of the offending value.

#include "scene/json_document.h"

#include "curves/types.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ct::json {

/// One value of a Document and its JSON pointer.
class Node {
 public:
  Node(const Document& doc, const Json& value, std::string pointer)
      : m_doc(&doc), m_value(&value), m_pointer(std::move(pointer)) {}

  const Json& json() const { return *m_value; }
  const std::string& pointer() const { return m_pointer; }
  const Document& document() const { return *m_doc; }
  SourceLoc loc() const { return m_doc->valueLoc(m_pointer); }

  /// Throws SceneError located at this value.
  [[noreturn]] void fail(const std::string& message) const { m_doc->fail(m_pointer, message); }

  bool isObject() const { return m_value->is_object(); }
  bool isArray() const { return m_value->is_array(); }
  bool isString() const { return m_value->is_string(); }
  bool isNumber() const { return m_value->is_number(); }
  bool isBool() const { return m_value->is_boolean(); }

  /// Array elements (requires an array). at() refuses an element the document deferred:
  /// element() reads those.
  std::size_t size() const;
  Node at(std::size_t i) const;
  /// Requires an array of between minCount and maxCount elements.
  const Node& requireArray(std::size_t minCount = 0, std::size_t maxCount = SIZE_MAX) const;
  const Node& requireObject() const;

  /// A finite number, within [lo, hi] when given.
  double number(double lo = -1e300, double hi = 1e300) const;
  /// A number > 0.
  double positive(double hi = 1e300) const;
  /// An integral number within [lo, hi].
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  /// A non-negative integer (the whole range of uint64).
  std::uint64_t unsignedInteger() const;
  bool boolean() const;
  std::string string() const;
  /// One of `names` (the index); a near miss gets a suggestion.
  std::size_t choice(const std::vector<std::string>& names, std::string_view what) const;
  /// A point: [x, y] (z = 0) or [x, y, z].
  Vec3 point() const;
  /// Exactly three numbers.
  Vec3 vec3() const;
  /// An RGB colour: [r, g, b] of non-negative numbers, or one number for grey.
  Vec3 color() const;
  /// An array of points with a count in [minCount, maxCount].
  std::vector<Vec3> points(std::size_t minCount, std::size_t maxCount) const;
  /// An array of finite numbers with a count in [minCount, maxCount].
  std::vector<double> numbers(std::size_t minCount, std::size_t maxCount) const;

  /// "a string (\"abc\")", "an array of 2 elements", ... for messages.
  std::string describe() const;

 private:
  [[noreturn]] void typeError(const std::string& expected) const;
  /// Element i as number() of it would return it, read without making its Node (and its
  /// pointer string, needed only for a message: at 10^6 curves, 16 strings per curve).
  double elementNumber(std::size_t i, double lo, double hi) const;

  const Document* m_doc;
  const Json* m_value;
  std::string m_pointer;
};

/// Element i of `array`, also when its document deferred it (Deferral): then it is parsed
/// now into `holder`, which must outlive the node returned.
Node element(const Node& array, std::size_t i, std::optional<Document>& holder);

/// An object whose keys are checked up front: keys outside `allowed` are
/// errors with a suggestion; keys listed in `foreign` (valid for another type
/// of the same thing) get "does not apply to <context>" instead.
class ObjectReader {
 public:
  ObjectReader(const Node& node, std::vector<std::string> allowed, std::string context = {},
               const std::vector<std::string>& foreign = {});

  const Node& node() const { return m_node; }
  bool has(std::string_view key) const;
  std::optional<Node> get(std::string_view key) const;
  /// The member, or an error "missing key `key`" at the object.
  Node require(std::string_view key) const;

  double number(std::string_view key, double def, double lo = -1e300, double hi = 1e300) const;
  std::int64_t integer(std::string_view key, std::int64_t def, std::int64_t lo,
                       std::int64_t hi) const;
  bool boolean(std::string_view key, bool def) const;
  std::string string(std::string_view key, const std::string& def) const;
  Vec3 vec3(std::string_view key, const Vec3& def) const;
  Vec3 point(std::string_view key, const Vec3& def) const;
  Vec3 color(std::string_view key, const Vec3& def) const;
  /// Index into names of the value, or def when the key is absent.
  std::size_t choice(std::string_view key, const std::vector<std::string>& names, std::size_t def,
                     std::string_view what) const;

 private:
  void checkAllowed(std::string_view key) const;

  Node m_node;
  std::vector<std::string> m_allowed;
  std::string m_context;
};

}  // namespace ct::json
