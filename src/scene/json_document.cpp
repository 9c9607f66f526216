#include "scene/json_document.h"

#include <cstring>
#include <iterator>
#include <limits>

namespace ct::json {

std::string escapeToken(std::string_view token) {
  std::string r;
  r.reserve(token.size());
  for (char c : token) {
    if (c == '~')
      r += "~0";
    else if (c == '/')
      r += "~1";
    else
      r += c;
  }
  return r;
}

namespace {

/// A char iterator that publishes how far nlohmann's lexer has read. The SAX
/// events carry no positions, but each fires right after the token it
/// reports was scanned, so the read position locates the token.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, const char** sink) : m_p(p), m_sink(sink) {}
  reference operator*() const { return *m_p; }
  CountingIterator& operator++() {
    ++m_p;
    *m_sink = m_p;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return m_p == o.m_p; }
  bool operator!=(const CountingIterator& o) const { return m_p != o.m_p; }

 private:
  const char* m_p;
  const char** m_sink;
};

bool isNumberChar(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

/// nlohmann's message without its "[json.exception...] parse error at line L, column C: " prefix.
std::string plainMessage(const std::string& what) {
  std::string s = what;
  if (!s.empty() && s[0] == '[') {
    const std::size_t close = s.find("] ");
    if (close != std::string::npos) s = s.substr(close + 2);
  }
  const std::string prefix = "parse error";
  if (s.compare(0, prefix.size(), prefix) == 0) {
    const std::size_t column = s.find("column ");
    const std::size_t colon = s.find(": ", column == std::string::npos ? 0 : column);
    if (colon != std::string::npos) s = s.substr(colon + 2);
  }
  return s;
}

}  // namespace

/// Builds the DOM from SAX events and records the byte offset of every value and key.
class LocatingSax {
 public:
  using NumberInteger = Json::number_integer_t;
  using NumberUnsigned = Json::number_unsigned_t;
  using NumberFloat = Json::number_float_t;

  LocatingSax(Document& doc, const char* const* cursor) : m_doc(doc), m_cursor(cursor) {}

  bool null() { return add(nullptr, literalStart(4)); }
  bool boolean(bool v) { return add(v, literalStart(v ? 4 : 5)); }
  bool number_integer(NumberInteger v) { return add(v, numberStart()); }
  bool number_unsigned(NumberUnsigned v) { return add(v, numberStart()); }
  bool number_float(NumberFloat v, const std::string&) { return add(v, numberStart()); }
  bool string(std::string& v) { return add(std::move(v), stringStart()); }
  bool binary(Json::binary_t&) { return false; }  // text JSON has no binary values

  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    Frame& top = m_stack.back();
    const std::size_t start = stringStart();
    const std::string pointer = top.pointer + "/" + escapeToken(k);
    if (top.container->contains(k)) {
      m_doc.m_keyOffsets[pointer] = static_cast<std::uint32_t>(start);
      m_doc.fail(pointer, "duplicate key `" + k + "`", true);
    }
    m_doc.m_keyOffsets[pointer] = static_cast<std::uint32_t>(start);
    top.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) {
    // position counts the characters read, including the offending one.
    std::size_t offset = position > 0 ? position - 1 : 0;
    if (ex.id == 406) offset = numberStart();  // number overflow: point at the number
    offset = std::min(offset, m_doc.m_text.size());
    const SourceLoc loc = m_doc.locFromOffset("", offset);
    std::string message = plainMessage(ex.what());
    if (ex.id == 406) message += " (numbers must be finite doubles)";
    throw SceneError(loc, message);
  }

 private:
  struct Frame {
    Json* container;
    std::string pointer;
    std::string key;
    std::size_t index = 0;
  };

  std::size_t readPos() const { return static_cast<std::size_t>(*m_cursor - m_doc.m_text.data()); }

  std::size_t literalStart(std::size_t length) const { return readPos() - length; }

  std::size_t stringStart() const {
    // The lexer stopped right after the closing quote; walk back to the
    // opening one (the first quote not escaped by an odd run of backslashes).
    const std::string& t = m_doc.m_text;
    std::size_t i = readPos() >= 2 ? readPos() - 2 : 0;
    while (i > 0) {
      if (t[i] == '"') {
        std::size_t backslashes = 0;
        while (i > backslashes && t[i - 1 - backslashes] == '\\') ++backslashes;
        if (backslashes % 2 == 0) break;
      }
      --i;
    }
    return i;
  }

  std::size_t numberStart() const {
    // A number is recognised one character late (the lexer reads one past it).
    const std::string& t = m_doc.m_text;
    std::size_t p = std::min(readPos(), t.size());
    if (p > 0 && !isNumberChar(t[p - 1])) --p;
    while (p > 0 && isNumberChar(t[p - 1])) --p;
    return p;
  }

  Json* insert(Json value, std::size_t start) {
    std::string pointer;
    Json* slot;
    if (m_stack.empty()) {
      m_doc.m_root = std::move(value);
      slot = &m_doc.m_root;
    } else {
      Frame& top = m_stack.back();
      if (top.container->is_object()) {
        pointer = top.pointer + "/" + escapeToken(top.key);
        slot = &((*top.container)[top.key] = std::move(value));
      } else {
        pointer = top.pointer + "/" + std::to_string(top.index++);
        top.container->push_back(std::move(value));
        slot = &top.container->back();
      }
    }
    m_doc.m_valueOffsets[pointer] = static_cast<std::uint32_t>(start);
    m_lastPointer = std::move(pointer);
    return slot;
  }

  bool add(Json value, std::size_t start) {
    insert(std::move(value), start);
    return true;
  }

  bool open(Json empty) {
    Json* slot = insert(std::move(empty), readPos() - 1);
    m_stack.push_back(Frame{slot, m_lastPointer, {}, 0});
    return true;
  }

  bool close() {
    m_stack.pop_back();
    return true;
  }

  Document& m_doc;
  const char* const* m_cursor;
  std::vector<Frame> m_stack;
  std::string m_lastPointer;
};

Document::Document(std::string text, std::string file)
    : m_file(std::move(file)), m_text(std::move(text)) {
  if (m_text.size() >= std::numeric_limits<std::uint32_t>::max())
    throw SceneError(SourceLoc{m_file, "", 0, 0}, "file too large for a scene description");
  m_lineStarts.push_back(0);
  for (std::size_t i = 0; i < m_text.size(); ++i)
    if (m_text[i] == '\n') m_lineStarts.push_back(i + 1);

  const char* cursor = m_text.data();
  const char* begin = m_text.data();
  const char* end = begin + m_text.size();
  LocatingSax sax(*this, &cursor);
  nlohmann::ordered_json::sax_parse(CountingIterator(begin, &cursor), CountingIterator(end, &cursor),
                                    &sax, nlohmann::json::input_format_t::json, true, true);
}

SourceLoc Document::locFromOffset(const std::string& pointer, std::size_t offset) const {
  SourceLoc loc{m_file, pointer, 0, 0};
  auto it = std::upper_bound(m_lineStarts.begin(), m_lineStarts.end(), offset);
  const std::size_t lineIndex = static_cast<std::size_t>(it - m_lineStarts.begin()) - 1;
  loc.line = static_cast<int>(lineIndex + 1);
  // Columns count characters, not bytes: skip UTF-8 continuation bytes.
  int column = 1;
  for (std::size_t i = m_lineStarts[lineIndex]; i < offset && i < m_text.size(); ++i)
    if ((static_cast<unsigned char>(m_text[i]) & 0xC0) != 0x80) ++column;
  loc.column = column;
  return loc;
}

SourceLoc Document::valueLoc(const std::string& pointer) const {
  auto it = m_valueOffsets.find(pointer);
  if (it == m_valueOffsets.end()) return SourceLoc{m_file, pointer, 0, 0};
  return locFromOffset(pointer, it->second);
}

SourceLoc Document::keyLoc(const std::string& pointer) const {
  auto it = m_keyOffsets.find(pointer);
  if (it == m_keyOffsets.end()) return valueLoc(pointer);
  return locFromOffset(pointer, it->second);
}

bool Document::fromOverride(const std::string& pointer) const {
  if (m_overridden.empty()) return false;
  std::string p = pointer;
  while (true) {
    if (m_overridden.count(p)) return true;
    if (p.empty()) return false;
    p.erase(p.rfind('/'));
  }
}

void Document::fail(const std::string& pointer, const std::string& message, bool atKey) const {
  SourceLoc loc = atKey ? keyLoc(pointer) : valueLoc(pointer);
  throw SceneError(loc, fromOverride(pointer) ? message + " (value set by --set)" : message);
}

namespace {

/// Splits a JSON pointer into unescaped reference tokens.
std::vector<std::string> splitPointer(const std::string& pointer) {
  std::vector<std::string> tokens;
  std::size_t pos = 1;
  while (pos <= pointer.size()) {
    std::size_t next = pointer.find('/', pos);
    if (next == std::string::npos) next = pointer.size();
    std::string raw = pointer.substr(pos, next - pos), tok;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '~' && i + 1 < raw.size() && (raw[i + 1] == '0' || raw[i + 1] == '1')) {
        tok += raw[i + 1] == '0' ? '~' : '/';
        ++i;
      } else {
        tok += raw[i];
      }
    }
    tokens.push_back(std::move(tok));
    pos = next + 1;
  }
  return tokens;
}

const char* typeName(const Json& j) {
  if (j.is_object()) return "an object";
  if (j.is_array()) return "an array";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  return "null";
}

}  // namespace

void Document::applyOverride(const SceneOverride& o) {
  const SourceLoc where{m_file, o.pointer, 0, 0};
  if (!o.pointer.empty() && o.pointer[0] != '/')
    throw SceneError(where, "--set: a JSON pointer starts with `/`, got `" + o.pointer + "`");
  Json value = Json::parse(o.value, nullptr, false, true);
  if (value.is_discarded()) value = o.value;  // not JSON: take the text as a string

  Json* cur = &m_root;
  std::string curPointer;
  const std::vector<std::string> tokens = o.pointer.empty() ? std::vector<std::string>{}
                                                            : splitPointer(o.pointer);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& tok = tokens[i];
    const bool last = i + 1 == tokens.size();
    if (cur->is_null()) *cur = Json::object();
    if (cur->is_object()) {
      curPointer += '/';
      curPointer += escapeToken(tok);
      if (!last && !cur->contains(tok)) (*cur)[tok] = Json::object();
      cur = &(*cur)[tok];
    } else if (cur->is_array()) {
      std::size_t index = cur->size();
      if (tok != "-") {
        const bool digits = !tok.empty() && tok.find_first_not_of("0123456789") == std::string::npos &&
                            (tok.size() == 1 || tok[0] != '0') && tok.size() < 10;
        if (!digits)
          throw SceneError(where, "--set: `" + tok + "` is not an array index (of " + curPointer +
                                      ")");
        index = std::stoul(tok);
        if (index > cur->size())
          throw SceneError(where, "--set: array index " + tok + " is out of range (" +
                                      curPointer + " has " + std::to_string(cur->size()) +
                                      " elements)");
      }
      if (index == cur->size()) cur->push_back(last ? Json() : Json::object());
      curPointer += '/';
      curPointer += std::to_string(index);
      cur = &(*cur)[index];
    } else {
      throw SceneError(where, std::string("--set: cannot descend into ") +
                                  (curPointer.empty() ? "the document" : curPointer) + ", which is " +
                                  typeName(*cur));
    }
  }
  *cur = std::move(value);

  // Locations inside the replaced value no longer describe it.
  const std::string prefix = curPointer + "/";
  for (auto* map : {&m_valueOffsets, &m_keyOffsets}) {
    for (auto it = map->begin(); it != map->end();) {
      if (it->first.compare(0, prefix.size(), prefix) == 0 ||
          (it->first == curPointer && map == &m_valueOffsets))
        it = map->erase(it);
      else
        ++it;
    }
  }
  m_overridden.insert(curPointer);
}

}  // namespace ct::json
