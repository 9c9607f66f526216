// The located JSON document: every value and key has the line and column where it starts.

#include "scene/json_document.h"

#include "scene_test_support.h"

#include <filesystem>
#include <fstream>
#include <sstream>

using ct::test::lineColOf;

namespace {

void expectAt(const ct::json::Document& doc, const std::string& text, const std::string& pointer,
              const std::string& needle, int occurrence = 0) {
  const ct::SourceLoc loc = doc.valueLoc(pointer);
  const auto [line, col] = lineColOf(text, needle, occurrence);
  EXPECT_EQ(loc.line, line) << pointer;
  EXPECT_EQ(loc.column, col) << pointer;
  EXPECT_EQ(loc.path, pointer);
  EXPECT_EQ(loc.file, "doc.json");
}

}  // namespace

TEST(JsonDocument, EveryValueIsLocated) {
  const std::string text =
      "{\n"
      "  \"a\": 1,\n"
      "  \"b\":   [true, false, null, -2.5e3, \"s\\\"q\"],\n"
      "  /* comment */ \"c\": {\"d~e/f\": {\"g\": []}},\n"
      "  \"h\": 12345678901234567890\n"
      "}";
  const ct::json::Document doc(text, "doc.json");
  expectAt(doc, text, "", "{");
  expectAt(doc, text, "/a", "1");
  expectAt(doc, text, "/b", "[true");
  expectAt(doc, text, "/b/0", "true");
  expectAt(doc, text, "/b/1", "false");
  expectAt(doc, text, "/b/2", "null");
  expectAt(doc, text, "/b/3", "-2.5e3");
  expectAt(doc, text, "/b/4", "\"s\\\"q\"");
  expectAt(doc, text, "/c", "{\"d~e");
  expectAt(doc, text, "/c/d~0e~1f", "{\"g\"");
  expectAt(doc, text, "/c/d~0e~1f/g", "[]");
  expectAt(doc, text, "/h", "12345678901234567890");
  // Keys are located too.
  const ct::SourceLoc key = doc.keyLoc("/c/d~0e~1f/g");
  EXPECT_EQ(key.line, 4);
  EXPECT_EQ(key.column, lineColOf(text, "\"g\"").second);
  // And the DOM is what the text says.
  EXPECT_EQ(doc.root()["b"][4].get<std::string>(), "s\"q");
  EXPECT_EQ(doc.root()["h"].get<std::uint64_t>(), 12345678901234567890ULL);
  // Keys keep file order.
  std::vector<std::string> keys;
  for (const auto& [k, v] : doc.root().items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"a", "b", "c", "h"}));
}

TEST(JsonDocument, NumberAtEndOfInputAndBeforeComment) {
  {
    const std::string text = "  42";
    const ct::json::Document doc(text, "doc.json");
    expectAt(doc, text, "", "42");
  }
  {
    const std::string text = "[1//c\n,22/*x*/]";
    const ct::json::Document doc(text, "doc.json");
    expectAt(doc, text, "/0", "1");
    expectAt(doc, text, "/1", "22");
  }
}

TEST(JsonDocument, ManyValuesStayConsistent) {
  // A generated document: the location of /k/i is found independently by search.
  std::string text = "{\"k\": [\n";
  for (int i = 0; i < 500; ++i)
    text += std::string(i ? ",\n" : "") + std::string(static_cast<std::size_t>(i % 7), ' ') + "[" +
            std::to_string(i) + ".5, \"v" + std::to_string(i) + "\"]";
  text += "\n]}";
  const ct::json::Document doc(text, "doc.json");
  for (int i = 0; i < 500; i += 37) {
    std::string element = "/k/";
    element += std::to_string(i);
    std::string number = "[";
    number += std::to_string(i);
    std::string str = "\"v";
    str += std::to_string(i);
    // The number starts one column after its '['.
    const ct::SourceLoc n = doc.valueLoc(element + "/0");
    EXPECT_EQ(n.line, lineColOf(text, number + ".5").first);
    EXPECT_EQ(n.column, lineColOf(text, number + ".5").second + 1);
    const ct::SourceLoc s = doc.valueLoc(element + "/1");
    EXPECT_EQ(s.column, lineColOf(text, str + "\"").second);
  }
}

TEST(JsonDocument, ColumnsCountCharactersOnLongLinesWithUtf8) {
  // One line far longer than the column checkpoints, with two-byte characters
  // in strings on both sides of every checkpoint: the column of each value must
  // be its character (not byte) index, counted here independently.
  std::string text = "[";
  std::vector<std::size_t> starts;
  for (int i = 0; i < 3000; ++i) {
    if (i) text += ", ";
    starts.push_back(text.size());
    text += (i % 3 == 0) ? "\"\xC3\xA9t\xC3\xA9\"" : "1.5";
  }
  text += "]";
  const ct::json::Document doc(text, "doc.json");
  for (int i : {0, 1, 2, 500, 1499, 2048, 2999}) {
    const std::size_t start = starts[static_cast<std::size_t>(i)];
    int characters = 0;
    for (std::size_t b = 0; b < start; ++b)
      if ((static_cast<unsigned char>(text[b]) & 0xC0) != 0x80) ++characters;
    const ct::SourceLoc loc = doc.valueLoc("/" + std::to_string(i));
    EXPECT_EQ(loc.line, 1);
    EXPECT_EQ(loc.column, characters + 1) << i;
  }
}

TEST(JsonDocument, WideObjectsKeepMembersValuesAndLocations) {
  // Objects wider than the room reserved for small ones (a curve has five or six keys)
  // grow by hand, moving the members: every member, nested subtrees included, must keep
  // its value, its order and its location, at every width up to 40.
  for (int width : {1, 5, 6, 7, 13, 40}) {
    std::string text = "{";
    for (int i = 0; i < width; ++i)
      text += std::string(i ? ",\n " : "") + "\"m" + std::to_string(i) + "\": {\"p\": [[" +
              std::to_string(1000 + i) + ", 1, 2]], \"s\": \"x" + std::to_string(i) + "\"}";
    text += "}";
    const ct::json::Document doc(text, "doc.json");
    ASSERT_EQ(doc.root().size(), static_cast<std::size_t>(width));
    int expected = 0;
    for (const auto& [k, v] : doc.root().items()) {
      const std::string m = "m" + std::to_string(expected);
      EXPECT_EQ(k, m);
      EXPECT_EQ(v["p"][0][0].get<int>(), 1000 + expected);
      EXPECT_EQ(v["s"].get<std::string>(), "x" + std::to_string(expected));
      expectAt(doc, text, "/" + m + "/p/0/0", std::to_string(1000 + expected) + ",");
      expectAt(doc, text, "/" + m + "/s", "\"x" + std::to_string(expected) + "\"");
      const ct::SourceLoc key = doc.keyLoc("/" + m);
      EXPECT_EQ(key.column, lineColOf(text, "\"" + m + "\"").second) << m;
      ++expected;
    }
  }
}

TEST(JsonDocument, OverridesAddLocationNodesWithoutDisturbingTheOthers) {
  const std::string text = "{\"a\": [10, 20], \"b\": {\"c\": 1}}";
  ct::json::Document doc(text, "doc.json");
  doc.applyOverride({"/a/-", "30"});
  doc.applyOverride({"/b/d/e", "2"});
  doc.applyOverride({"/z", "[1, 2]"});
  EXPECT_EQ(doc.root()["a"].size(), 3u);
  EXPECT_EQ(doc.root()["b"]["d"]["e"].get<int>(), 2);
  // The values from the file keep their places; the new ones have none.
  expectAt(doc, text, "/a/0", "10");
  expectAt(doc, text, "/a/1", "20");
  expectAt(doc, text, "/b/c", "1}");
  EXPECT_EQ(doc.valueLoc("/a/2").line, 0);
  EXPECT_EQ(doc.valueLoc("/b/d/e").line, 0);
  EXPECT_EQ(doc.valueLoc("/z").line, 0);
  EXPECT_TRUE(doc.fromOverride("/b/d/e"));
  EXPECT_FALSE(doc.fromOverride("/b/c"));
}

namespace {

using ct::json::Deferral;
using ct::json::Document;
using ct::json::Json;

/// Every pointer of `value` (at `pointer`), depth first.
void collectPointers(const Json& value, const std::string& pointer, std::vector<std::string>& out) {
  out.push_back(pointer);
  if (value.is_object()) {
    for (const auto& [k, v] : value.items()) collectPointers(v, pointer + "/" + ct::json::escapeToken(k), out);
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) collectPointers(value[i], pointer + "/" + std::to_string(i), out);
  }
}

/// The SceneError a Document of text throws (a test failure if none).
ct::SceneError documentError(const std::string& text, Deferral deferral) {
  try {
    const Document doc(text, "doc.json", deferral);
  } catch (const ct::SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a SceneError for:\n" << text;
  return ct::SceneError(ct::SourceLoc{}, "no error");
}

/// The SceneError a skimmed Document of text gives a reader: its constructor's, or, when an
/// element of `arrayPointer` fails to parse, confirmSyntax's (as parseScene reports it).
ct::SceneError skimmedError(const std::string& text, const std::string& arrayPointer = "/curves") {
  try {
    const Document doc(text, "doc.json", Deferral::Curves);
    for (std::size_t i = 0; doc.isDeferred(arrayPointer, i); ++i) {
      try {
        const Document element(doc, arrayPointer, i);
      } catch (const ct::SceneError&) {
        EXPECT_TRUE(doc.skimmed());
        doc.confirmSyntax();
        ADD_FAILURE() << "confirmSyntax found no error for:\n" << text;
        throw;
      }
    }
  } catch (const ct::SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a SceneError for:\n" << text;
  return ct::SceneError(ct::SourceLoc{}, "no error");
}

}  // namespace

namespace {

/// Holds a deferred parse of text to the whole parse: every value inside every deferred
/// element, parsed on its own, must equal it and sit at the same line, column and key
/// location. `expectDeferred[i]`: whether element i of /curves is deferred (scalars are kept).
void expectReadBackAsWhole(const std::string& text, Deferral deferral, const std::vector<bool>& expectDeferred) {
  const Document eager(text, "doc.json");
  const Document deferred(text, "doc.json", deferral);
  EXPECT_EQ(deferred.valueCount(), eager.valueCount());
  const Json& curves = eager.root()["curves"];
  ASSERT_EQ(deferred.root()["curves"].size(), curves.size());
  ASSERT_EQ(expectDeferred.size(), curves.size());
  // Other members are parsed whole, scalar elements are kept, containers deferred.
  EXPECT_EQ(deferred.root()["film"], eager.root()["film"]);
  EXPECT_EQ(deferred.root()["lights"], eager.root()["lights"]);
  EXPECT_FALSE(eager.isDeferred("/curves", 0));
  for (std::size_t i = 0; i < curves.size(); ++i) {
    EXPECT_EQ(deferred.isDeferred("/curves", i), expectDeferred[i]) << i;
    const std::string at = "/curves/" + std::to_string(i);
    EXPECT_EQ(deferred.valueLoc(at).line, eager.valueLoc(at).line) << at;
    EXPECT_EQ(deferred.valueLoc(at).column, eager.valueLoc(at).column) << at;
    if (!expectDeferred[i]) {
      EXPECT_EQ(deferred.root()["curves"][i], curves[i]);
      continue;
    }
    const Document element(deferred, "/curves", i);
    EXPECT_EQ(element.root(), curves[i]) << at;
    std::vector<std::string> pointers;
    collectPointers(curves[i], at, pointers);
    for (const std::string& p : pointers) {
      EXPECT_TRUE(element.contains(p)) << p;
      const ct::SourceLoc a = eager.valueLoc(p), b = element.valueLoc(p);
      EXPECT_EQ(b.line, a.line) << p;
      EXPECT_EQ(b.column, a.column) << p;
      EXPECT_EQ(b.path, p);
      EXPECT_EQ(b.file, "doc.json");
      EXPECT_GT(b.line, 0) << p;
      EXPECT_EQ(element.keyLoc(p).column, eager.keyLoc(p).column) << p;
    }
    // Pointers outside the element are not its values (nor a sibling's that shares a prefix).
    EXPECT_FALSE(element.contains("/film"));
    EXPECT_FALSE(element.contains(at + "0"));
    EXPECT_EQ(element.valueLoc("/film/spp").line, 0);
  }
}

}  // namespace

TEST(JsonDocument, DeferredCurvesReadBackAsTheWholeParseHasThem) {
  // Multi-byte characters before a value on its line, elements spanning lines, comments
  // and strings that hold brackets, commas and escaped quotes, within and between elements.
  const std::string skimmable =
      "{\"film\": {\"spp\": 2},\n"
      " \"curves\": [\n"
      "  {\"name\": \"\xC3\xA9t\xC3\xA9\", \"type\": \"bezier\", \"points\": [[0, 0], [1, 1]], \"radius\": {\"k\": [1, 2]}},\n"
      "  // ], {\"x\": 1} \"\n"
      "  [1, [2, {\"a\": \"b\\\"}]\\\\\", \"c:\": [true, false, null, -1.5e3]}]], /* ] } \" */\r\n"
      "\t{\"type\": /* ] } */ \"circle\",\n"
      "   \"center\": [0, 0, 0], \"e\": {}, \"f\": [], \"g\": [[]]} , {}\n"
      " ],\n"
      " \"lights\": [{\"type\": \"point\"}]}";
  // Scalar elements are kept in the DOM: the quick scan gives the array to the lexer.
  const std::string withScalars =
      "{\"film\": {\"spp\": 2},\n"
      " \"curves\": [\n"
      "  {\"name\": \"\xC3\xA9t\xC3\xA9\", \"type\": \"bezier\", \"points\": [[0, 0], [1, 1]], \"radius\": {\"k\": [1, 2]}},\n"
      "  7, null,\n"
      "  [1, [2, {\"a\": \"b\\\"}\"}]],\n"
      "  {\"type\": /* ] } */ \"circle\",\n"
      "   \"center\": [0, 0, 0]}\n"
      " ],\n"
      " \"lights\": [{\"type\": \"point\"}]}";
  for (const Deferral deferral : {Deferral::Curves, Deferral::CurvesLexed}) {
    SCOPED_TRACE(deferral == Deferral::Curves ? "skimmed" : "lexed");
    expectReadBackAsWhole(skimmable, deferral, {true, true, true, true});
    expectReadBackAsWhole(withScalars, deferral, {true, false, false, true, true});
  }
  EXPECT_TRUE(Document(skimmable, "doc.json", Deferral::Curves).skimmed());
  EXPECT_FALSE(Document(skimmable, "doc.json", Deferral::CurvesLexed).skimmed());
  EXPECT_FALSE(Document(withScalars, "doc.json", Deferral::Curves).skimmed());
  // Columns count characters: the name's two 2-byte characters come before `type` on its line.
  const Document deferred(skimmable, "doc.json", Deferral::Curves);
  const Document first(deferred, "/curves", 0);
  EXPECT_EQ(first.valueLoc("/curves/0/type").column, lineColOf(skimmable, "\"bezier\"").second - 2);
}

TEST(JsonDocument, ARootArrayOfCurvesIsDeferredToo) {
  const std::string text = "[{\"type\": \"bezier\"},\n {\"type\": \"lagrange\", \"points\": [[1, 2]]}]";
  const Document eager(text, "doc.json");
  const Document deferred(text, "doc.json", Deferral::Curves);
  ASSERT_TRUE(deferred.isDeferred("", 1));
  const Document element(deferred, "", 1);
  EXPECT_EQ(element.root(), eager.root()[1]);
  EXPECT_EQ(element.valueLoc("/1/points/0/1").line, 2);
  EXPECT_EQ(element.valueLoc("/1/points/0/1").column, eager.valueLoc("/1/points/0/1").column);
  // Only the root object's `curves` is deferred, not a member of that name deeper down.
  const Document nested("{\"a\": {\"curves\": [{\"x\": 1}]}}", "doc.json", Deferral::Curves);
  EXPECT_FALSE(nested.isDeferred("/a/curves", 0));
  EXPECT_EQ(nested.root()["a"]["curves"][0]["x"].get<int>(), 1);
}

TEST(JsonDocument, DeferredElementsReportTheErrorsOfTheWholeParse) {
  // Syntax, duplicate keys, nesting: the lexing first pass finds them with the whole parse's
  // message and location, before anything is read from the document; after the quick scan,
  // an element that fails to parse has confirmSyntax report the same.
  std::string deep = "{\"curves\": [";
  for (int i = 0; i < 600; ++i) deep += "[";
  const std::vector<std::string> texts = {
      "{\"curves\": [{\"type\": \"bezier\",\n \"points\": [[0, 0] [1, 1]]}]}",
      "{\"curves\": [{}, {\"type\": \"bezier\", \"motion\": {\"a\": 1,\n \"a\": 2}}]}",
      "{\"curves\": [{\"type\": \"bezier\", \"type\": \"lagrange\"}]}",
      "{\"curves\": [[1, {\"k\": [1, 2, {\"x\": 1, \"y\": 2, \"x\": 3}]}]]}",
      "{\"curves\": [{\"r\": 1e999}]}",
      "{\"curves\": [{\"r\": tru}]}",
      deep,
      // What the quick scan of the curves does not look at, or gives up on.
      "{\"curves\": [{\"a\": \"x\\q\"}]}",
      "{\"curves\": [{\"a\": \"\x01\"}]}",
      "{\"curves\": [{\"a\": \"\xff\"}]}",
      "{\"curves\": [{\"a\": \"x",
      "{\"curves\": [{\"a\": 1} {\"b\": 2}]}",
      "{\"curves\": [{\"a\": 1},]}",
      "{\"curves\": [{\"a\": /x 1}]}",
      "{\"curves\": [{\"a\": 1 /* ]}]}",
      "{\"curves\": [{\"a\": [1}]]}",
      "{\"curves\": [{\"a\": 01}]}",
      std::string("{\"curves\": [{\"a\": 1") + '\0' + "}]}",
      std::string("{\"curves\": [{\"a\": 1}") + '\0' + "]}",
      "{\"curves\": [{\"a\": [1 2]}], \"film\": }",
      "{\"curves\": [{\"a\": 1}], \"film\": }",
      "{\"curves\": [{\"a\": 1}]} trailing",
      "{\"curves\": [{}, {\"a\": 1, \"b\": {\"c\": 2}, \"a\": 3}]}",
  };
  for (const std::string& text : texts) {
    const ct::SceneError a = documentError(text, Deferral::None);
    for (const ct::SceneError& b : {documentError(text, Deferral::CurvesLexed), skimmedError(text)}) {
      EXPECT_EQ(std::string(b.what()), std::string(a.what())) << text.substr(0, 80);
      EXPECT_EQ(b.loc().path, a.loc().path);
      EXPECT_GT(b.loc().line, 0) << a.what();
    }
  }
  // The duplicate key's pointer runs through the deferred element.
  EXPECT_EQ(documentError(texts[3], Deferral::CurvesLexed).loc().path, "/curves/0/1/k/2/x");
  EXPECT_EQ(documentError(texts[1], Deferral::CurvesLexed).loc().path, "/curves/1/motion/a");
}

TEST(JsonDocument, OverridesThatReachTheCurvesKeepThemParsedWhole) {
  using ct::json::deferralFor;
  EXPECT_EQ(deferralFor({}), Deferral::Curves);
  EXPECT_EQ(deferralFor({{"/film/spp", "4"}, {"/camera/fov", "30"}}), Deferral::Curves);
  EXPECT_EQ(deferralFor({{"/curvesx", "1"}}), Deferral::Curves);
  for (const char* p : {"", "/curves", "/curves/0/radius", "/curves/-", "/0/radius", "/-", "/12"})
    EXPECT_EQ(deferralFor({{"/film/spp", "4"}, {p, "1"}}), Deferral::None) << p;
}

namespace {

/// What a parse made of the curves, or the message it threw: equal strings, equal outcomes.
std::string parseOutcome(const std::string& text, const std::string& path, Deferral deferral) {
  try {
    const ct::SceneDesc s = ct::parseSceneWith(text, path, {}, deferral);
    std::ostringstream out;
    out.precision(17);
    out << s.curves.size() << " curves, " << s.materials.size() << " materials, " << s.lights.size()
        << " lights\n";
    for (const ct::CurveDesc& c : s.curves) {
      out << c.name << " " << c.curve->kind() << " " << c.loc.file << ":" << c.loc.line << ":" << c.loc.column
          << " " << c.loc.path << " material " << c.material << " shape " << static_cast<int>(c.shape)
          << " motion " << (c.motion != nullptr) << " radius";
      for (double r : c.radius.values) out << " " << r;
      for (const ct::Vec3& p : c.curve->controlPoints()) out << " (" << p.x << " " << p.y << " " << p.z << ")";
      out << "\n";
    }
    return out.str();
  } catch (const ct::SceneError& e) {
    return std::string("error: ") + e.what();
  }
}

}  // namespace

TEST(JsonDocument, DeferredAndWholeParsesMakeTheSameScenesAndErrors) {
  // Every shipped scene (curve file entries, motion, overlays, ...) and scenes with errors
  // inside and outside the curves: the deferred parse must give what the whole parse gives.
  std::vector<std::pair<std::string, std::string>> cases;  // path, text
  const std::filesystem::path dir = std::filesystem::path(CT_SOURCE_DIR) / "scenes";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    std::stringstream ss;
    ss << in.rdbuf();
    cases.emplace_back(entry.path().string(), ss.str());
  }
  ASSERT_GE(cases.size(), 10u);
  for (const char* text : {
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "material": "nope"}]})",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "name": "a"},
                          {"type": "bezier", "points": [[0,0],[1,1]], "name": "a"}]})",
           R"({"curves": [{"type": "lagrange", "points": [[0,0],[1,1],[2,0]], "params": [0, 0.5, 0.5]}]})",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]]}, 5]})",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]]}], "film": {"spp": -1}})",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "radius": -1}], "film": {"spp": 2}})",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "material": "m"}],
               "materials": {"m": {"type": "diffuse"}}})",
           R"([{"type": "bezier", "points": [[0,0],[1,1]]}, {"type": "bspline", "degree": 1,
               "points": [[0,0],[1,1],[2,0]], "knots": [0, 0, 0.7, 0.6, 1]}])",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "file": "x.hair"}]})",
           // A semantic error met before a syntax error inside a curve: the syntax error wins,
           // as in the whole parse (another section, an earlier curve, an override).
           R"({"film": {"spp": -1}, "curves": [{"type": "bezier", "points": [[0,0] [1,1]]}]})",
           R"({"curves": [{"type": "nope"}, {"type": "bezier", "points": [[0,0],[1,1]], "radius": 1 2}]})",
           R"({"curves": [{"type": "bezier", "points": [[0,0],[1,1]], "material": "m"}, {"a": 1, "a": 2}]})",
       })
    cases.emplace_back("scene.json", text);
  int errors = 0;
  int skimmed = 0;
  for (const auto& [path, text] : cases) {
    const std::string whole = parseOutcome(text, path, Deferral::None);
    EXPECT_EQ(parseOutcome(text, path, Deferral::Curves), whole) << path << "\n" << text.substr(0, 200);
    EXPECT_EQ(parseOutcome(text, path, Deferral::CurvesLexed), whole) << path << "\n" << text.substr(0, 200);
    errors += whole.rfind("error: ", 0) == 0;
    try {
      skimmed += Document(text, path, Deferral::Curves).skimmed();
    } catch (const ct::SceneError&) {
    }
  }
  EXPECT_GE(errors, 10);  // the error cases do fail (each in its own way, checked elsewhere)
  EXPECT_GE(skimmed, 10);
}
