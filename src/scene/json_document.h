#pragma once
// INTERNAL to src/scene (includes nlohmann/json.hpp; never include it from a
// public header). A parsed JSON document that remembers where every value and
// every object key came from, so that semantic errors found later can print
// `file:line:col: /json/pointer: message`.

#include "scene/scene_parser.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace ct::json {

/// Keys keep their file order, so errors and materials come out in the order written.
using Json = nlohmann::ordered_json;

/// Escapes one JSON pointer reference token ("~" -> "~0", "/" -> "~1").
std::string escapeToken(std::string_view token);

/// Which arrays a Document leaves unparsed element by element. Loading a scene file of 10^6
/// strands (3 * 10^7 values) as one DOM with locations peaked at 2.3 GB and took 10.5 s. With
/// the curves deferred, the parse keeps only where each element's text lies; each element is
/// parsed on its own when it is read (Document's element constructor), in parallel, and freed
/// after: 0.7 GB and 4.7 s.
enum class Deferral {
  None,
  /// The elements of the root object's "curves" array, or of a root array (a bare list of
  /// curves), when they are objects or arrays. The first pass finds them by a quick scan of
  /// brackets, strings and comments, which checks their syntax only as each is parsed:
  /// confirmSyntax() then reports the error the whole parse reports.
  Curves,
  /// As Curves, but the first pass lexes the elements, so that it reports their syntax
  /// errors, duplicate keys, nesting and the value limit at the same place as the whole
  /// parse. (What Curves falls back on; the tests hold the three to the same results.)
  CurvesLexed,
};

/// Deferral::Curves, unless an override may reach into the curves: overrides edit the DOM,
/// which holds no deferred element.
Deferral deferralFor(const std::vector<SceneOverride>& overrides);

class Document {
 public:
  /// Parses `text` (// and /* */ comments allowed), recording the location of every
  /// value and key. Throws SceneError with line and column on syntax errors,
  /// number overflow and duplicate keys.
  Document(std::string text, std::string file, Deferral deferral = Deferral::None);

  /// Element `index` of the array at `arrayPointer` of `source`, deferred there, parsed on
  /// its own: its values, and their locations in source's file, are those a parse of the
  /// whole file gives, and its pointers are the whole file's (root() is at
  /// arrayPointer/index). `source` must outlive it.
  Document(const Document& source, const std::string& arrayPointer, std::size_t index);

  /// True when element i of the array at arrayPointer was deferred: root() holds null in
  /// its place, and the element constructor parses it.
  bool isDeferred(const std::string& arrayPointer, std::size_t i) const {
    return !m_deferredSpans.empty() && arrayPointer == m_deferredPointer && i < m_deferredSpans.size() &&
           m_deferredSpans[i].begin != LocNode::kUnknown;
  }

  /// Whether the deferred elements were found by the quick scan (Deferral::Curves), which
  /// leaves their syntax to be checked as each element is parsed.
  bool skimmed() const { return m_skimmed; }
  /// The JSON values the parse counted against its limit (those of deferred elements too).
  std::size_t valueCount() const { return m_valueCount; }

  /// Throws the first syntax error of the file (the whole parse's message and location),
  /// if a skimmed element holds one; else nothing. A reader that meets any error in a
  /// skimmed document calls it first: the whole parse would have stopped at that error.
  void confirmSyntax() const;

  const std::string& file() const { return m_file.str(); }
  const Json& root() const { return m_root; }

  /// Whether `pointer` (a pointer of the whole file) names a value of this document.
  bool contains(const std::string& pointer) const;

  /// Where the value at `pointer` starts; line 0 when unknown (e.g. set by --set).
  SourceLoc valueLoc(const std::string& pointer) const;
  /// Where the key of the object member at `pointer` starts (falls back to the value).
  SourceLoc keyLoc(const std::string& pointer) const;
  /// True when the value at pointer, or one of its parents, was replaced by an override.
  bool fromOverride(const std::string& pointer) const;

  /// Applies `--set pointer=value` (value parsed as JSON, else taken as a string),
  /// creating missing object members on the way; "-" appends to an array.
  void applyOverride(const SceneOverride& o);

  /// Throws SceneError at the value (or key) at pointer.
  [[noreturn]] void fail(const std::string& pointer, const std::string& message,
                         bool atKey = false) const;

  /// Where one value (and its key, in an object) starts; its children mirror the
  /// JSON value's elements or members in order and sit side by side in m_locPool,
  /// from `first` on. A tree rather than a map keyed by pointer strings (no string
  /// per value), and pooled rather than a vector per node: 16 bytes per value, where
  /// a vector each had made the locations outweigh the 10^5 curves they describe.
  struct LocNode {
    static constexpr std::uint32_t kUnknown = 0xFFFFFFFFu;
    std::uint32_t value = kUnknown;
    std::uint32_t key = kUnknown;
    std::uint32_t first = 0;  ///< index of the first child in m_locPool
    std::uint32_t count = 0;  ///< number of children
  };

 private:
  friend class LocatingSax;
  /// The whole text of source parsed again, with `deferral` (confirmSyntax).
  Document(const Document& source, Deferral deferral);
  SourceLoc locFromOffset(const std::string& pointer, std::uint32_t offset) const;
  /// Whether pointer (of the whole file) is m_root or inside it; `rest` gets the part below m_root.
  bool insideRoot(const std::string& pointer, std::string& rest) const;
  /// The location node at pointer, or nullptr when the pointer does not resolve.
  const LocNode* findLoc(const std::string& pointer) const;
  /// Gives node `at` (m_rootLoc for kRootLoc, else m_locPool[at]) room for `count`
  /// children, keeping those it has, and returns the index of its first child.
  std::uint32_t growChildren(std::uint32_t at, std::uint32_t count);
  LocNode& locAt(std::uint32_t at) { return at == kRootLoc ? m_rootLoc : m_locPool[at]; }
  static constexpr std::uint32_t kRootLoc = LocNode::kUnknown;

  /// Parses text()[begin, end) into m_root and m_locPool.
  void parse(std::size_t begin, std::size_t end, Deferral deferral);
  /// The document that holds the text and its line tables: this one, or an element's source.
  const Document& source() const { return m_source ? *m_source : *this; }
  std::string_view text() const { return source().m_text; }

  /// Where a deferred element's text lies (byte offsets; begin kUnknown: not deferred).
  struct Span {
    std::uint32_t begin = LocNode::kUnknown;
    std::uint32_t end = LocNode::kUnknown;
  };

  FileName m_file;  ///< interned: an element's Document copies a pointer
  std::string m_text;
  const Document* m_source = nullptr;  ///< an element's source document (null: this one)
  std::string m_rootPointer;  ///< the pointer of m_root in the file (empty but for an element)
  std::string m_deferredPointer;  ///< the array whose elements were deferred
  std::vector<Span> m_deferredSpans;  ///< one per element of that array
  bool m_skimmed = false;  ///< the spans were found by the quick scan
  std::size_t m_valueCount = 0;
  /// UTF-8 continuation bytes before offset (for character columns).
  std::size_t continuationBefore(std::size_t offset) const;

  static constexpr std::size_t kColumnBlock = 4096;
  std::vector<std::size_t> m_lineStarts;
  std::vector<std::uint32_t> m_continuationBefore;  ///< continuation bytes before each kColumnBlock-byte block
  Json m_root;
  LocNode m_rootLoc;
  std::vector<LocNode> m_locPool;
  std::unordered_set<std::string> m_overridden;
};

}  // namespace ct::json

namespace ct {

/// parseScene with the document's deferral given rather than chosen from the overrides:
/// the tests and the scene fuzzer hold the two parses to the same scenes and messages.
SceneDesc parseSceneWith(std::string text, const std::string& path,
                         const std::vector<SceneOverride>& overrides, json::Deferral deferral);

}  // namespace ct
