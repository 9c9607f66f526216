#include "scene/json_reader.h"

#include "curves/check.h"
#include "scene/suggest.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ct::json {

namespace {

/// Coordinates beyond this are surely a mistake and would overflow in products.
constexpr double kMaxCoordinate = 1e12;

std::string shortNumber(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

std::string Node::describe() const {
  const Json& j = *m_value;
  if (j.is_object()) return "an object";
  if (j.is_array())
    return "an array of " + std::to_string(j.size()) + (j.size() == 1 ? " element" : " elements");
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return "a string (\"" + s + "\")";
  }
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_number()) return "the number " + shortNumber(j.get<double>());
  return "null";
}

void Node::typeError(const std::string& expected) const {
  fail("expected " + expected + ", got " + describe());
}

std::size_t Node::size() const {
  CT_CHECK(m_value->is_array());
  return m_value->size();
}

Node Node::at(std::size_t i) const {
  CT_CHECK(m_value->is_array() && i < m_value->size() && !m_doc->isDeferred(m_pointer, i));
  return Node(*m_doc, (*m_value)[i], m_pointer + "/" + std::to_string(i));
}

Node element(const Node& array, std::size_t i, std::optional<Document>& holder) {
  if (!array.document().isDeferred(array.pointer(), i)) return array.at(i);
  holder.emplace(array.document(), array.pointer(), i);
  return Node(*holder, holder->root(), array.pointer() + "/" + std::to_string(i));
}

const Node& Node::requireArray(std::size_t minCount, std::size_t maxCount) const {
  if (!isArray()) typeError("an array");
  const std::size_t n = m_value->size();
  if (n < minCount || n > maxCount) {
    if (minCount == maxCount)
      fail("expected an array of " + std::to_string(minCount) + " elements, got " +
           std::to_string(n));
    if (n < minCount)
      fail("expected at least " + std::to_string(minCount) + " elements, got " + std::to_string(n));
    fail("too many elements: at most " + std::to_string(maxCount) + " allowed, got " +
         std::to_string(n));
  }
  return *this;
}

const Node& Node::requireObject() const {
  if (!isObject()) typeError("an object");
  return *this;
}

double Node::number(double lo, double hi) const {
  if (!isNumber()) typeError("a number");
  const double v = m_value->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  if (v < lo || v > hi) {
    if (hi >= 1e300) fail("must be at least " + shortNumber(lo) + ", got " + shortNumber(v));
    if (lo <= -1e300) fail("must be at most " + shortNumber(hi) + ", got " + shortNumber(v));
    fail("must be between " + shortNumber(lo) + " and " + shortNumber(hi) + ", got " +
         shortNumber(v));
  }
  return v;
}

double Node::positive(double hi) const {
  const double v = number();
  if (!(v > 0.0)) fail("must be positive, got " + shortNumber(v));
  if (v > hi) fail("must be at most " + shortNumber(hi) + ", got " + shortNumber(v));
  return v;
}

std::int64_t Node::integer(std::int64_t lo, std::int64_t hi) const {
  if (!isNumber()) typeError("an integer");
  const std::string range =
      hi == INT64_MAX ? "must be at least " + std::to_string(lo)
                      : "must be between " + std::to_string(lo) + " and " + std::to_string(hi);
  if (m_value->is_number_float()) {
    const double d = m_value->get<double>();
    if (!std::isfinite(d) || d != std::floor(d)) typeError("an integer");
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      fail(range + ", got " + shortNumber(d));
    return static_cast<std::int64_t>(d);
  }
  if (m_value->is_number_unsigned()) {
    const auto u = m_value->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(u) < lo)
      fail(range + ", got " + std::to_string(u));
    return static_cast<std::int64_t>(u);
  }
  const auto v = m_value->get<std::int64_t>();
  if (v < lo || v > hi) fail(range + ", got " + std::to_string(v));
  return v;
}

std::uint64_t Node::unsignedInteger() const {
  if (m_value->is_number_unsigned()) return m_value->get<std::uint64_t>();
  return static_cast<std::uint64_t>(integer(0, INT64_MAX));
}

bool Node::boolean() const {
  if (!isBool()) typeError("true or false");
  return m_value->get<bool>();
}

std::string Node::string() const {
  if (!isString()) typeError("a string");
  return m_value->get<std::string>();
}

std::size_t Node::choice(const std::vector<std::string>& names, std::string_view what) const {
  if (!isString()) typeError("a string (" + quotedList(names) + ")");
  const std::string v = m_value->get<std::string>();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == v) return i;
  fail("unknown " + std::string(what) + " `" + v + "`" + didYouMean(v, names) + " (expected " +
       quotedList(names) + ")");
}

double Node::elementNumber(std::size_t i, double lo, double hi) const {
  const Json& e = (*m_value)[i];
  if (e.is_number()) {
    const double v = e.get<double>();
    if (std::isfinite(v) && v >= lo && v <= hi) return v;
  }
  return at(i).number(lo, hi);  // throws the located message
}

Vec3 Node::point() const {
  if (!isArray() || m_value->size() < 2 || m_value->size() > 3)
    typeError("a point [x, y] or [x, y, z]");
  Vec3 p(0.0);
  for (std::size_t i = 0; i < m_value->size(); ++i)
    p[static_cast<int>(i)] = elementNumber(i, -kMaxCoordinate, kMaxCoordinate);
  return p;
}

Vec3 Node::vec3() const {
  if (!isArray() || m_value->size() != 3) typeError("an array of 3 numbers [x, y, z]");
  return Vec3(elementNumber(0, -kMaxCoordinate, kMaxCoordinate),
              elementNumber(1, -kMaxCoordinate, kMaxCoordinate),
              elementNumber(2, -kMaxCoordinate, kMaxCoordinate));
}

Vec3 Node::color() const {
  if (isNumber()) return Vec3(number(0.0));
  if (!isArray() || m_value->size() != 3) typeError("an RGB colour [r, g, b] or one number");
  return Vec3(elementNumber(0, 0.0, 1e300), elementNumber(1, 0.0, 1e300), elementNumber(2, 0.0, 1e300));
}

std::vector<Vec3> Node::points(std::size_t minCount, std::size_t maxCount) const {
  if (!isArray()) typeError("an array of points");
  const std::size_t n = m_value->size();
  if (n > maxCount)
    fail("too many points: at most " + std::to_string(maxCount) + " allowed, got " +
         std::to_string(n));
  if (n < minCount)
    fail("expected at least " + std::to_string(minCount) + " points, got " + std::to_string(n));
  std::vector<Vec3> r;
  r.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    // A point that point() would accept is read in place; the others go through point()
    // for its message.
    const Json& e = (*m_value)[i];
    Vec3 p(0.0);
    bool plain = e.is_array() && e.size() >= 2 && e.size() <= 3;
    for (std::size_t k = 0; plain && k < e.size(); ++k) {
      const double v = e[k].is_number() ? e[k].get<double>() : NAN;
      plain = std::isfinite(v) && v >= -kMaxCoordinate && v <= kMaxCoordinate;
      p[static_cast<int>(k)] = v;
    }
    r.push_back(plain ? p : at(i).point());
  }
  return r;
}

std::vector<double> Node::numbers(std::size_t minCount, std::size_t maxCount) const {
  if (!isArray()) typeError("an array of numbers");
  const std::size_t n = m_value->size();
  if (n > maxCount)
    fail("too many numbers: at most " + std::to_string(maxCount) + " allowed, got " +
         std::to_string(n));
  if (n < minCount)
    fail("expected at least " + std::to_string(minCount) + " numbers, got " + std::to_string(n));
  std::vector<double> r;
  r.reserve(n);
  for (std::size_t i = 0; i < n; ++i) r.push_back(elementNumber(i, -1e300, 1e300));
  return r;
}

ObjectReader::ObjectReader(const Node& node, std::vector<std::string> allowed, std::string context,
                           const std::vector<std::string>& foreign)
    : m_node(node), m_allowed(std::move(allowed)), m_context(std::move(context)) {
  node.requireObject();
  // "comment" is accepted everywhere so scene files can carry notes.
  m_allowed.push_back("comment");
  for (const auto& [key, value] : node.json().items()) {
    (void)value;
    if (std::find(m_allowed.begin(), m_allowed.end(), key) != m_allowed.end()) continue;
    const std::string pointer = node.pointer() + "/" + escapeToken(key);
    if (std::find(foreign.begin(), foreign.end(), key) != foreign.end())
      node.document().fail(pointer, "key `" + key + "` does not apply to " + m_context, true);
    std::vector<std::string> candidates = m_allowed;
    candidates.pop_back();  // never suggest "comment"
    node.document().fail(pointer,
                         "unknown key `" + key + "`" +
                             (m_context.empty() ? std::string() : " in " + m_context) +
                             didYouMean(key, candidates),
                         true);
  }
}

void ObjectReader::checkAllowed(std::string_view key) const {
  CT_CHECK(std::find(m_allowed.begin(), m_allowed.end(), key) != m_allowed.end());
}

bool ObjectReader::has(std::string_view key) const {
  checkAllowed(key);
  return m_node.json().contains(std::string(key));
}

std::optional<Node> ObjectReader::get(std::string_view key) const {
  checkAllowed(key);
  const std::string k(key);
  auto it = m_node.json().find(k);
  if (it == m_node.json().end()) return std::nullopt;
  return Node(m_node.document(), *it, m_node.pointer() + "/" + escapeToken(k));
}

Node ObjectReader::require(std::string_view key) const {
  if (auto n = get(key)) return *n;
  m_node.fail("missing key `" + std::string(key) + "`" +
              (m_context.empty() ? std::string() : " (required for " + m_context + ")"));
}

double ObjectReader::number(std::string_view key, double def, double lo, double hi) const {
  auto n = get(key);
  return n ? n->number(lo, hi) : def;
}

std::int64_t ObjectReader::integer(std::string_view key, std::int64_t def, std::int64_t lo,
                                   std::int64_t hi) const {
  auto n = get(key);
  return n ? n->integer(lo, hi) : def;
}

bool ObjectReader::boolean(std::string_view key, bool def) const {
  auto n = get(key);
  return n ? n->boolean() : def;
}

std::string ObjectReader::string(std::string_view key, const std::string& def) const {
  auto n = get(key);
  return n ? n->string() : def;
}

Vec3 ObjectReader::vec3(std::string_view key, const Vec3& def) const {
  auto n = get(key);
  return n ? n->vec3() : def;
}

Vec3 ObjectReader::point(std::string_view key, const Vec3& def) const {
  auto n = get(key);
  return n ? n->point() : def;
}

Vec3 ObjectReader::color(std::string_view key, const Vec3& def) const {
  auto n = get(key);
  return n ? n->color() : def;
}

std::size_t ObjectReader::choice(std::string_view key, const std::vector<std::string>& names,
                                 std::size_t def, std::string_view what) const {
  auto n = get(key);
  return n ? n->choice(names, what) : def;
}

}  // namespace ct::json
