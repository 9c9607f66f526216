#include "scene/json_document.h"

#include "curves/check.h"

#include <algorithm>
#include <bitset>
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

/// A char iterator for nlohmann's lexer whose read position is the parse's cursor, shared
/// with the SAX handler. The SAX events carry no positions, but each fires right after the
/// token it reports was scanned, so the cursor locates the token; and a handler that has
/// skimmed a deferred array moves the cursor to its closing bracket, which the lexer then
/// reads next. The end iterator sits at a fixed place.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  explicit CountingIterator(const char** cursor) : m_cursor(cursor) {}
  explicit CountingIterator(const char* fixed) : m_fixed(fixed) {}
  reference operator*() const { return *at(); }
  CountingIterator& operator++() {
    ++*m_cursor;  // only the begin iterator is advanced
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return at() == o.at(); }
  bool operator!=(const CountingIterator& o) const { return at() != o.at(); }

 private:
  const char* at() const { return m_cursor ? *m_cursor : m_fixed; }
  const char** m_cursor = nullptr;
  const char* m_fixed = nullptr;
};

/// Deeper nesting is surely not a scene, and the location tree is destroyed recursively.
constexpr std::size_t kMaxNesting = 512;
/// About 3 GB of parsed document; a 10^6-strand scene of 8 points per strand has 33 million.
constexpr std::size_t kMaxValues = 64'000'000;

/// What a number or a literal (true, false, null) is written with.
bool isTokenChar(char c) {
  const char lower = static_cast<char>(c | 0x20);
  return (c >= '0' && c <= '9') || (lower >= 'a' && lower <= 'z') || c == '+' || c == '-' || c == '.';
}

bool isNumberChar(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

/// What a quick scan of a deferred array found: where each element's text lies, how many
/// JSON values they hold, and where the array's closing bracket is.
struct Skim {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> spans;  ///< [begin, end) of each element
  std::size_t values = 0;
  std::size_t close = 0;
};

/// Goes over the elements of the array whose '[' ends just before `p`, without converting a
/// number or building a string: the first pass of a 10^6-strand file lexed every number of
/// every curve with nlohmann's lexer (2.4 of the load's 7 s), only to throw it away, and the
/// element's own parse lexes it again. The scan checks only what marks out the elements
/// (strings, comments, brackets) and what lies between them (white space, comments, one
/// comma); each element is then parsed, and so checked in full, on its own. Valid JSON is
/// scanned exactly. Anything it is not sure of (an element that is not an object or array,
/// stray text between elements, a NUL byte, a bad comment, nesting near the limit) makes it
/// give up (false), and the first pass lexes the array as it always did.
bool skimElements(std::string_view t, std::size_t p, std::size_t end, std::size_t depthBase, Skim& out) {
  // White space and comments, as nlohmann's lexer skips them (comments are allowed).
  const auto skipSpace = [&]() {
    while (p < end) {
      const char c = t[p];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        ++p;
        continue;
      }
      if (c != '/' || p + 1 >= end) return true;
      if (t[p + 1] == '/') {
        p += 2;
        while (p < end && t[p] != '\n' && t[p] != '\r') {
          if (t[p] == '\0') return false;  // the lexer ends the comment there: not ours to judge
          ++p;
        }
      } else if (t[p + 1] == '*') {
        const std::size_t close = t.find("*/", p + 2);
        if (close == std::string_view::npos || close + 2 > end ||
            t.substr(p + 2, close - p - 2).find('\0') != std::string_view::npos)
          return false;
        p = close + 2;
      } else {
        return true;  // not a comment: the caller sees the '/'
      }
    }
    return true;
  };
  // One element, an object or array at t[p]: p ends just past its closing bracket.
  std::bitset<kMaxNesting> isObject;
  const auto skimElement = [&]() {
    std::size_t depth = 0;
    bool keyNext = false;  // the next string is an object's key, not a value
    while (p < end) {
      const char c = t[p];
      switch (c) {
        case ' ': case '\t': case '\n': case '\r': case '/':
          if (!skipSpace() || p >= end || t[p] == '/') return false;
          break;
        case '{': case '[':
          if (depthBase + depth >= kMaxNesting) return false;  // the lexing pass says where
          ++out.values;
          isObject[depth++] = c == '{';
          keyNext = c == '{';
          ++p;
          break;
        case '}': case ']':
          ++p;
          if (--depth == 0) return true;
          keyNext = false;
          break;
        case '"':
          if (!keyNext) ++out.values;
          keyNext = false;
          for (++p; p < end && t[p] != '"'; ++p)
            if (t[p] == '\\') ++p;  // an escaped character, perhaps a quote
          if (p >= end) return false;
          ++p;
          break;
        case ':':
          keyNext = false;
          ++p;
          break;
        case ',':
          keyNext = isObject[depth - 1];
          ++p;
          break;
        case '\0':
          return false;  // the lexer's end of input
        default:  // a number or a literal; anything else is refused by the element's parse
          ++out.values;
          keyNext = false;
          do ++p;
          while (p < end && isTokenChar(t[p]));
      }
    }
    return false;
  };

  if (!skipSpace()) return false;
  if (p < end && t[p] == ']') {
    out.close = p;
    return true;
  }
  while (true) {
    if (!skipSpace() || p >= end || (t[p] != '{' && t[p] != '[')) return false;
    const std::size_t begin = p;
    if (!skimElement()) return false;
    out.spans.emplace_back(static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(p));
    if (!skipSpace() || p >= end) return false;
    if (t[p] == ']') {
      out.close = p;
      return true;
    }
    if (t[p] != ',') return false;
    ++p;
  }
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
/// Inside a deferred element (Deferral) it builds nothing: it only checks what the parse of
/// a whole file checks (duplicate keys, nesting, the number of values) and, when the element
/// closes, records where its text lies.
class LocatingSax {
 public:
  using NumberInteger = Json::number_integer_t;
  using NumberUnsigned = Json::number_unsigned_t;
  using NumberFloat = Json::number_float_t;

  LocatingSax(Document& doc, const char** cursor, std::size_t end, Deferral deferral)
      : m_doc(doc), m_text(doc.text()), m_cursor(cursor), m_end(end), m_deferral(deferral) {}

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
    const auto offset = static_cast<std::uint32_t>(stringStart());
    if (m_skipDepth > 0) {
      SkipFrame& top = m_skip[m_skipDepth - 1];
      if (std::find(top.keys.begin(), top.keys.end(), k) != top.keys.end()) duplicateKey(k, offset);
      top.keys.push_back(k);
      top.key = std::move(k);
      return true;
    }
    Frame& top = m_stack.back();
    top.keyOffset = offset;
    if (top.container->contains(k)) duplicateKey(k, offset);
    top.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) {
    // position counts the characters the lexer read from the parse's start, including the
    // offending one. (Not those of a skimmed array; but errors of a skimmed parse are not
    // reported: the Document parses again, lexing the array.)
    std::size_t offset = m_parseBegin + (position > 0 ? position - 1 : 0);
    if (ex.id == 406) offset = numberStart();  // number overflow: point at the number
    offset = std::min(offset, m_text.size());
    const SourceLoc loc = m_doc.locFromOffset("", static_cast<std::uint32_t>(offset));
    std::string message = plainMessage(ex.what());
    if (ex.id == 406) message += " (numbers must be finite doubles)";
    throw SceneError(loc, message);
  }

  void setParseBegin(std::size_t begin) { m_parseBegin = begin; }
  std::size_t values() const { return m_values; }

 private:
  /// An open container: its value, where its own location node is (Document::kRootLoc
  /// or an index into m_scratch) and where its children's nodes start in m_scratch.
  struct Frame {
    Json* container;
    std::uint32_t self;
    std::size_t childBegin;
    std::string key;
    std::uint32_t keyOffset = Document::LocNode::kUnknown;
    bool defers = false;  ///< its object and array elements are deferred
  };

  /// An open container inside a deferred element: enough to check keys and name pointers.
  struct SkipFrame {
    bool object = false;
    std::size_t count = 0;  ///< elements so far (arrays)
    std::string key;        ///< the current member (objects)
    std::vector<std::string> keys;
  };

  [[noreturn]] void duplicateKey(const std::string& k, std::uint32_t offset) const {
    const std::string pointer = currentPointer() + "/" + escapeToken(k);
    throw SceneError(m_doc.locFromOffset(pointer, offset), "duplicate key `" + k + "`");
  }

  std::size_t readPos() const { return static_cast<std::size_t>(*m_cursor - m_text.data()); }

  std::size_t literalStart(std::size_t length) const { return readPos() - length; }

  std::size_t stringStart() const {
    // The lexer stopped right after the closing quote; walk back to the
    // opening one (the first quote not escaped by an odd run of backslashes).
    const std::string_view t = m_text;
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
    const std::string_view t = m_text;
    std::size_t p = std::min(readPos(), t.size());
    if (p > 0 && !isNumberChar(t[p - 1])) --p;
    while (p > 0 && isNumberChar(t[p - 1])) --p;
    return p;
  }

  /// The JSON pointer of the innermost open container (only needed for messages).
  std::string currentPointer() const {
    std::string p = m_doc.m_rootPointer;
    // Each open container names the next one; the last main frame names the first skip frame.
    const std::size_t depth = m_stack.size() + m_skipDepth;
    for (std::size_t i = 1; i < depth; ++i) {
      p += '/';
      if (i - 1 < m_stack.size()) {
        const Frame& parent = m_stack[i - 1];
        p += parent.container->is_object() ? escapeToken(parent.key)
                                           : std::to_string(parent.container->size() - 1);
      } else {
        const SkipFrame& parent = m_skip[i - 1 - m_stack.size()];
        p += parent.object ? escapeToken(parent.key) : std::to_string(parent.count - 1);
      }
    }
    return p;
  }

  void countValue(std::size_t start) {
    if (++m_values > kMaxValues)
      throw SceneError(m_doc.locFromOffset(currentPointer(), static_cast<std::uint32_t>(start)),
                       "the file holds more than " + std::to_string(kMaxValues) +
                           " JSON values, the most a scene may have");
  }

  /// Inserts value into the innermost container (or as the root); returns its slot and
  /// where its location node is (Document::kRootLoc or an index into m_scratch).
  std::pair<Json*, std::uint32_t> insert(Json value, std::size_t start) {
    countValue(start);
    Document::LocNode loc;
    loc.value = static_cast<std::uint32_t>(start);
    if (m_stack.empty()) {
      m_doc.m_root = std::move(value);
      m_doc.m_rootLoc = loc;
      return {&m_doc.m_root, Document::kRootLoc};
    }
    Frame& top = m_stack.back();
    Json* slot;
    if (top.container->is_object()) {
      loc.key = top.keyOffset;
      Json::object_t& members = *top.container->get_ptr<Json::object_t*>();
      makeRoomForOneMore(members);
      members.emplace_back(top.key, std::move(value));  // key() refused duplicates; the frame keeps the key for messages
      slot = &members.back().second;
    } else {
      top.container->push_back(std::move(value));
      slot = &top.container->back();
    }
    // Containers only grow at the innermost open level, so the pointers on
    // the stack (to enclosing values) stay valid.
    m_scratch.push_back(loc);
    return {slot, static_cast<std::uint32_t>(m_scratch.size() - 1)};
  }

  /// An ordered_map's members are pair<const string, json>, which a growing vector
  /// copies rather than moves: the members before the new one, whole subtrees (all
  /// the curves, when "curves" is not the last key), would be deep-copied. Growing
  /// by hand moves the values and copies only the keys.
  static void makeRoomForOneMore(Json::object_t& members) {
    if (members.size() < members.capacity()) return;
    Json::object_t bigger;
    bigger.reserve(std::max<std::size_t>(4, 2 * members.capacity()));
    for (auto& [k, v] : members) bigger.emplace_back(k, std::move(v));
    members.swap(bigger);
  }

  bool add(Json value, std::size_t start) {
    if (m_skipDepth > 0) {
      countValue(start);
      ++m_skip[m_skipDepth - 1].count;
      return true;
    }
    if (!m_stack.empty() && m_stack.back().defers) m_doc.m_deferredSpans.emplace_back();  // a scalar element is kept
    insert(std::move(value), start);
    return true;
  }

  /// Opens a container inside a deferred element (m_skip is reused, keeping its capacity).
  void openSkipped(bool object) {
    if (m_skipDepth == m_skip.size()) m_skip.emplace_back();
    SkipFrame& f = m_skip[m_skipDepth++];
    f.object = object;
    f.count = 0;
    f.key.clear();
    f.keys.clear();
  }

  /// The root array, or the root object's "curves" (Deferral::Curves).
  bool defersElements(const Json& opened) const {
    if (m_deferral == Deferral::None || !opened.is_array()) return false;
    return m_stack.empty() || (m_stack.size() == 1 && m_stack[0].container->is_object() && m_stack[0].key == "curves");
  }

  bool open(Json empty) {
    const std::size_t start = readPos() - 1;
    if (m_stack.size() + m_skipDepth >= kMaxNesting)
      throw SceneError(  // no pointer: it would be hundreds of levels long
          m_doc.locFromOffset("", static_cast<std::uint32_t>(start)),
          "arrays and objects nested more than " + std::to_string(kMaxNesting) + " levels deep");
    const bool object = empty.is_object();
    if (m_skipDepth > 0) {
      countValue(start);
      ++m_skip[m_skipDepth - 1].count;
      openSkipped(object);
      return true;
    }
    if (!m_stack.empty() && m_stack.back().defers) {
      // A deferred element: a null in its place, and its location as that of the value.
      m_doc.m_deferredSpans.push_back(Document::Span{static_cast<std::uint32_t>(start), Document::LocNode::kUnknown});
      insert(nullptr, start);
      openSkipped(object);
      return true;
    }
    const bool defers = defersElements(empty);
    auto [slot, self] = insert(std::move(empty), start);
    // Most containers of a scene are points and small objects: room for a few members
    // saves reallocations (10^6 points: a tenth of the parse); a curve has five or six keys.
    constexpr std::size_t kSmallArray = 4, kSmallObject = 6;
    if (slot->is_array() && !defers) slot->get_ptr<Json::array_t*>()->reserve(kSmallArray);
    if (slot->is_object()) slot->get_ptr<Json::object_t*>()->reserve(kSmallObject);
    if (defers) {
      m_doc.m_deferredPointer = currentPointer();
      if (!m_stack.empty()) m_doc.m_deferredPointer += "/curves";
      m_doc.m_deferredSpans.clear();
    }
    m_stack.push_back(Frame{slot, self, m_scratch.size(), {}, Document::LocNode::kUnknown, defers});
    if (defers && m_deferral == Deferral::Curves) skimDeferred();
    return true;
  }

  /// Finds the elements of the deferred array just opened by a quick scan (skimElements)
  /// and has the lexer go on from its closing bracket; when the scan gives up, the lexer
  /// reads the array as usual. The values are counted as the lexer would count them.
  void skimDeferred() {
    Skim skim;
    if (!skimElements(m_text, readPos(), m_end, m_stack.size(), skim)) return;
    if (m_values + skim.values > kMaxValues) return;  // the lexing pass says where
    Frame& top = m_stack.back();
    top.container->get_ptr<Json::array_t*>()->reserve(skim.spans.size());
    m_doc.m_deferredSpans.reserve(skim.spans.size());
    for (const auto& [begin, end] : skim.spans) {
      m_doc.m_deferredSpans.push_back(Document::Span{begin, end});
      insert(nullptr, begin);  // counts the element itself
    }
    m_values += skim.values - skim.spans.size();
    *m_cursor = m_text.data() + skim.close;
    m_doc.m_skimmed = true;
  }

  /// The children's nodes move from the scratch stack into the document's pool, side by side.
  bool close() {
    if (m_skipDepth > 0) {
      if (--m_skipDepth == 0) m_doc.m_deferredSpans.back().end = static_cast<std::uint32_t>(readPos());
      return true;
    }
    const Frame& f = m_stack.back();
    std::vector<Document::LocNode>& pool = m_doc.m_locPool;
    Document::LocNode& self = f.self == Document::kRootLoc ? m_doc.m_rootLoc : m_scratch[f.self];
    self.first = static_cast<std::uint32_t>(pool.size());
    self.count = static_cast<std::uint32_t>(m_scratch.size() - f.childBegin);
    pool.insert(pool.end(), m_scratch.begin() + static_cast<std::ptrdiff_t>(f.childBegin), m_scratch.end());
    m_scratch.resize(f.childBegin);
    m_stack.pop_back();
    return true;
  }

  Document& m_doc;
  std::string_view m_text;  ///< the whole file's text (offsets are into it)
  const char** m_cursor;
  std::size_t m_end;  ///< where the parse stops
  Deferral m_deferral;
  std::size_t m_parseBegin = 0;
  std::vector<Frame> m_stack;
  /// Location nodes of the open containers' children, innermost last.
  std::vector<Document::LocNode> m_scratch;
  std::vector<SkipFrame> m_skip;  ///< open containers inside a deferred element, m_skipDepth of them
  std::size_t m_skipDepth = 0;
  std::size_t m_values = 0;
};

Deferral deferralFor(const std::vector<SceneOverride>& overrides) {
  for (const SceneOverride& o : overrides) {
    // The root itself, the curves member, or an element of a root array.
    const std::string_view p = o.pointer;
    if (p.empty() || p == "/curves" || p.rfind("/curves/", 0) == 0) return Deferral::None;
    const std::size_t slash = p.find('/', 1);
    const std::string_view first = p.substr(1, slash == std::string_view::npos ? std::string_view::npos : slash - 1);
    if (first == "-" || (!first.empty() && first.find_first_not_of("0123456789") == std::string_view::npos))
      return Deferral::None;
  }
  return Deferral::Curves;
}

Document::Document(std::string text, std::string file, Deferral deferral)
    : m_file(std::move(file)), m_text(std::move(text)) {
  if (m_text.size() >= std::numeric_limits<std::uint32_t>::max())
    throw SceneError(SourceLoc{m_file, "", 0, 0}, "file too large for a scene description");
  m_lineStarts.push_back(0);
  std::uint32_t continuation = 0;
  for (std::size_t i = 0; i < m_text.size(); ++i) {
    if (i % kColumnBlock == 0) m_continuationBefore.push_back(continuation);
    if (m_text[i] == '\n') m_lineStarts.push_back(i + 1);
    if ((static_cast<unsigned char>(m_text[i]) & 0xC0) == 0x80) ++continuation;
  }
  try {
    parse(0, m_text.size(), deferral);
  } catch (const SceneError&) {
    // A skimmed element may hold the file's first error, before the one found (which the
    // lexing pass then meets too).
    confirmSyntax();
    throw;
  }
}

Document::Document(const Document& source, Deferral deferral) : m_file(source.m_file), m_source(&source.source()) {
  parse(0, text().size(), deferral);
}

void Document::confirmSyntax() const {
  if (!m_skimmed) return;
  const Document lexed(*this, Deferral::CurvesLexed);  // throws the file's first error, if any
}

Document::Document(const Document& source, const std::string& arrayPointer, std::size_t index)
    : m_file(source.m_file),
      m_source(&source.source()),
      m_rootPointer(arrayPointer + "/" + std::to_string(index)) {
  CT_CHECK(source.isDeferred(arrayPointer, index));
  const Span span = source.m_deferredSpans[index];
  parse(span.begin, span.end, Deferral::None);
}

void Document::parse(std::size_t begin, std::size_t end, Deferral deferral) {
  const std::string_view t = text();
  const char* cursor = t.data() + begin;
  // A whole file: room for as many location nodes as the text could hold values (one per
  // two bytes, at most kMaxValues), reserved, not touched, so the pool never moves while it
  // fills. An element is parsed once per curve: room for what a curve holds (about a value
  // per 10 bytes) rather than 16 bytes per 2 of its text, 1.7 KB for a 4-point strand.
  const std::size_t room = m_source ? (end - begin) / 8 + 8 : (end - begin) / 2 + 1;
  m_locPool.reserve(std::min(room, kMaxValues));
  LocatingSax sax(*this, &cursor, end, deferral);
  sax.setParseBegin(begin);
  nlohmann::ordered_json::sax_parse(CountingIterator(&cursor), CountingIterator(t.data() + end), &sax,
                                    nlohmann::json::input_format_t::json, true, true);
  m_valueCount = sax.values();
}

SourceLoc Document::locFromOffset(const std::string& pointer, std::uint32_t offset) const {
  SourceLoc loc{m_file, pointer, 0, 0};
  if (offset == LocNode::kUnknown) return loc;
  const Document& src = source();  // an element's offsets are into its source's text
  const std::vector<std::size_t>& lineStarts = src.m_lineStarts;
  const std::string_view t = src.m_text;
  auto it = std::upper_bound(lineStarts.begin(), lineStarts.end(), std::size_t{offset});
  const std::size_t lineIndex = static_cast<std::size_t>(it - lineStarts.begin()) - 1;
  loc.line = static_cast<int>(lineIndex + 1);
  // Columns count characters, not bytes: subtract the UTF-8 continuation bytes
  // between the line start and the offset.
  const std::size_t lineStart = lineStarts[lineIndex];
  const std::size_t end = std::min<std::size_t>(offset, t.size());
  const std::size_t bytes = end >= lineStart ? end - lineStart : 0;
  std::size_t continuation = 0;
  if (bytes <= kColumnBlock) {
    // The usual case: a short way into its line. Counting there is cheaper than two
    // checkpoint walks of up to kColumnBlock bytes each (a location is taken per curve).
    for (std::size_t i = lineStart; i < end; ++i)
      if ((static_cast<unsigned char>(t[i]) & 0xC0) == 0x80) ++continuation;
  } else {
    continuation = src.continuationBefore(end) - src.continuationBefore(lineStart);
  }
  loc.column = static_cast<int>(bytes - continuation + 1);
  return loc;
}

std::size_t Document::continuationBefore(std::size_t offset) const {
  // A checkpoint every kColumnBlock bytes keeps this O(kColumnBlock), so a scene
  // written on one very long line does not make every location lookup scan the line.
  // (Called on the source document, which holds the text and the checkpoints.)
  if (m_continuationBefore.empty()) return 0;
  const std::size_t block = std::min(offset / kColumnBlock, m_continuationBefore.size() - 1);
  std::size_t count = m_continuationBefore[block];
  for (std::size_t i = block * kColumnBlock; i < offset && i < m_text.size(); ++i)
    if ((static_cast<unsigned char>(m_text[i]) & 0xC0) == 0x80) ++count;
  return count;
}

namespace {

std::vector<std::string> splitPointer(const std::string& pointer);

/// Parses an array index token (digits, no leading zeros); false otherwise.
bool arrayIndex(const std::string& tok, std::size_t& index) {
  if (tok.empty() || tok.size() > 9 || tok.find_first_not_of("0123456789") != std::string::npos ||
      (tok.size() > 1 && tok[0] == '0'))
    return false;
  index = std::stoul(tok);
  return true;
}

/// Position of key among an object's members (they are stored in order).
std::size_t memberIndex(const Json& object, const std::string& key) {
  std::size_t i = 0;
  for (const auto& item : object.items()) {
    if (item.key() == key) return i;
    ++i;
  }
  return SIZE_MAX;
}

}  // namespace

const Document::LocNode* Document::findLoc(const std::string& pointer) const {
  const Json* j = &m_root;
  const LocNode* n = &m_rootLoc;
  std::string rest;
  if (!insideRoot(pointer, rest)) return nullptr;
  if (rest.empty()) return n;
  for (const std::string& tok : splitPointer(rest)) {
    std::size_t index = SIZE_MAX;
    if (j->is_object()) {
      index = memberIndex(*j, tok);
      if (index == SIZE_MAX) return nullptr;
      j = &(*j)[tok];
    } else if (j->is_array()) {
      if (!arrayIndex(tok, index) || index >= j->size()) return nullptr;
      j = &(*j)[index];
    } else {
      return nullptr;
    }
    if (index >= n->count) return nullptr;
    n = &m_locPool[n->first + index];
  }
  return n;
}

std::uint32_t Document::growChildren(std::uint32_t at, std::uint32_t count) {
  const LocNode n = locAt(at);
  if (count <= n.count) return n.first;
  // Overrides are rare: the children move to the end of the pool (the old slots stay unused).
  std::vector<LocNode> children(m_locPool.begin() + n.first, m_locPool.begin() + n.first + n.count);
  children.resize(count);
  const auto first = static_cast<std::uint32_t>(m_locPool.size());
  m_locPool.insert(m_locPool.end(), children.begin(), children.end());
  locAt(at).first = first;
  locAt(at).count = count;
  return first;
}

bool Document::insideRoot(const std::string& pointer, std::string& rest) const {
  // An element's root is at m_rootPointer: the rest of the pointer is inside it.
  const std::size_t n = m_rootPointer.size();
  if (pointer.compare(0, n, m_rootPointer) != 0 || (pointer.size() > n && pointer[n] != '/')) return false;
  rest = pointer.substr(n);
  return true;
}

bool Document::contains(const std::string& pointer) const {
  std::string rest;
  if (!insideRoot(pointer, rest)) return false;
  try {
    return m_root.contains(Json::json_pointer(rest));
  } catch (const std::exception&) {  // not a well-formed pointer
    return false;
  }
}

SourceLoc Document::valueLoc(const std::string& pointer) const {
  const LocNode* n = findLoc(pointer);
  return locFromOffset(pointer, n ? n->value : LocNode::kUnknown);
}

SourceLoc Document::keyLoc(const std::string& pointer) const {
  const LocNode* n = findLoc(pointer);
  if (!n) return SourceLoc{m_file, pointer, 0, 0};
  return locFromOffset(pointer, n->key != LocNode::kUnknown ? n->key : n->value);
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
  // The DOM holds no deferred element to edit: such documents are made for overrides
  // that do not reach them (deferralFor).
  CT_CHECK(m_deferredSpans.empty() || deferralFor({o}) == Deferral::Curves);
  if (!o.pointer.empty() && o.pointer[0] != '/')
    throw SceneError(where, "--set: a JSON pointer starts with `/`, got `" + o.pointer + "`");
  Json value = Json::parse(o.value, nullptr, false, true);
  if (value.is_discarded()) value = o.value;  // not JSON: take the text as a string

  // Walk the value and its location node side by side, creating what is missing.
  Json* cur = &m_root;
  std::uint32_t loc = kRootLoc;
  std::string curPointer;
  const std::vector<std::string> tokens =
      o.pointer.empty() ? std::vector<std::string>{} : splitPointer(o.pointer);
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& tok = tokens[i];
    const bool last = i + 1 == tokens.size();
    if (cur->is_null()) {
      *cur = Json::object();
      locAt(loc).count = 0;
    }
    std::size_t index = SIZE_MAX;
    if (cur->is_object()) {
      curPointer += '/';
      curPointer += escapeToken(tok);
      index = memberIndex(*cur, tok);
      if (index == SIZE_MAX) {
        (*cur)[tok] = last ? Json() : Json::object();  // new members go last, as in the tree
        index = cur->size() - 1;
      }
      cur = &(*cur)[tok];
    } else if (cur->is_array()) {
      index = cur->size();
      if (tok != "-") {
        if (!arrayIndex(tok, index))
          throw SceneError(where,
                           "--set: `" + tok + "` is not an array index (of " + curPointer + ")");
        if (index > cur->size())
          throw SceneError(where, "--set: array index " + tok + " is out of range (" + curPointer +
                                      " has " + std::to_string(cur->size()) + " elements)");
      }
      if (index == cur->size()) cur->push_back(last ? Json() : Json::object());
      curPointer += '/';
      curPointer += std::to_string(index);
      cur = &(*cur)[index];
    } else {
      throw SceneError(where, std::string("--set: cannot descend into ") +
                                  (curPointer.empty() ? "the document" : curPointer) +
                                  ", which is " + typeName(*cur));
    }
    loc = growChildren(loc, static_cast<std::uint32_t>(index + 1)) + static_cast<std::uint32_t>(index);
  }
  *cur = std::move(value);
  // The new value has no place in the file; its key (if it had one) keeps its location.
  locAt(loc).value = LocNode::kUnknown;
  locAt(loc).count = 0;
  m_overridden.insert(curPointer);
}

}  // namespace ct::json
