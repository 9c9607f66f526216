// pbrt scene text -> the curves of its Shape "curve" statements. A small lexer
// (strings with escapes, numbers, brackets, bare words, # comments) and a statement
// loop that keeps pbrt's graphics state as far as curves need it: the current
// transformation matrix with its stacks, shape attributes and object instances.

#include "scene/pbrt_file.h"

#include "curves/construction_input.h"
#include "scene/file_text.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>

namespace ct {

PbrtError::PbrtError(const std::string& file, int line, int column, const std::string& message)
    : std::runtime_error(line > 0 ? file + ":" + std::to_string(line) + ":" +
                                        std::to_string(column) + ": " + message
                                  : file + ": " + message),
      m_line(line),
      m_column(column) {}

namespace {

constexpr int kMaxIncludeDepth = 32;
constexpr std::size_t kMaxIncludedFiles = 10'000;
constexpr std::size_t kMaxStackDepth = 10'000;
constexpr std::uintmax_t kMaxPbrtFileBytes = 1ull << 30;

struct Token {
  enum class Kind { Word, String, Number, LBracket, RBracket, End } kind = Kind::End;
  std::string text;  ///< word or unescaped string
  double number = 0.0;
  int line = 0;
  int column = 0;
};

const char* kindName(Token::Kind k) {
  switch (k) {
    case Token::Kind::Word: return "a keyword";
    case Token::Kind::String: return "a string";
    case Token::Kind::Number: return "a number";
    case Token::Kind::LBracket: return "`[`";
    case Token::Kind::RBracket: return "`]`";
    case Token::Kind::End: return "the end of the file";
  }
  return "?";
}

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : m_text(text), m_file(file) {}

  const Token& peek() {
    if (!m_hasPeek) {
      m_peek = scan();
      m_hasPeek = true;
    }
    return m_peek;
  }
  Token next() {
    peek();
    m_hasPeek = false;
    return std::move(m_peek);
  }
  const std::string& file() const { return m_file; }
  [[noreturn]] void fail(const Token& at, const std::string& message) const {
    throw PbrtError(m_file, at.line, at.column, message);
  }

 private:
  char cur() const { return m_pos < m_text.size() ? m_text[m_pos] : '\0'; }
  void advance() {
    if (m_text[m_pos] == '\n') {
      ++m_line;
      m_col = 1;
    } else {
      ++m_col;
    }
    ++m_pos;
  }

  Token scan() {
    // Whitespace and comments.
    while (m_pos < m_text.size()) {
      const char c = cur();
      if (c == '#') {
        while (m_pos < m_text.size() && cur() != '\n') advance();
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
        advance();
      } else {
        break;
      }
    }
    Token t;
    t.line = m_line;
    t.column = m_col;
    if (m_pos >= m_text.size()) return t;
    const char c = cur();
    if (c == '[' || c == ']') {
      t.kind = c == '[' ? Token::Kind::LBracket : Token::Kind::RBracket;
      advance();
      return t;
    }
    if (c == '"') {
      t.kind = Token::Kind::String;
      advance();
      while (true) {
        if (m_pos >= m_text.size() || cur() == '\n')
          throw PbrtError(m_file, t.line, t.column, "unterminated string");
        char ch = cur();
        advance();
        if (ch == '"') break;
        if (ch == '\\') {
          if (m_pos >= m_text.size()) throw PbrtError(m_file, t.line, t.column, "unterminated string");
          const char e = cur();
          advance();
          switch (e) {
            case 'n': ch = '\n'; break;
            case 't': ch = '\t'; break;
            case 'r': ch = '\r'; break;
            case 'b': ch = '\b'; break;
            case 'f': ch = '\f'; break;
            default: ch = e; break;  // \\, \", \' and anything else: the character itself
          }
        }
        t.text.push_back(ch);
      }
      return t;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.') {
      t.kind = Token::Kind::Number;
      const std::size_t start = m_pos;
      while (m_pos < m_text.size()) {
        const char d = cur();
        if (std::isalnum(static_cast<unsigned char>(d)) || d == '.' || d == '-' || d == '+')
          advance();
        else
          break;
      }
      std::string_view s = m_text.substr(start, m_pos - start);
      if (!s.empty() && s[0] == '+') s.remove_prefix(1);
      const auto res = std::from_chars(s.data(), s.data() + s.size(), t.number);
      if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(t.number))
        throw PbrtError(m_file, t.line, t.column,
                        "malformed number `" + std::string(m_text.substr(start, m_pos - start)) + "`");
      return t;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      t.kind = Token::Kind::Word;
      while (m_pos < m_text.size() &&
             (std::isalnum(static_cast<unsigned char>(cur())) || cur() == '_'))
        t.text.push_back(m_text[m_pos]), advance();
      return t;
    }
    throw PbrtError(m_file, t.line, t.column,
                    std::string("unexpected character `") + c + "` (byte " +
                        std::to_string(static_cast<unsigned char>(c)) + ")");
  }

  std::string_view m_text;
  const std::string& m_file;
  std::size_t m_pos = 0;
  int m_line = 1;
  int m_col = 1;
  Token m_peek;
  bool m_hasPeek = false;
};

bool isBoolWord(const Token& t) {
  return t.kind == Token::Kind::Word && (t.text == "true" || t.text == "false");
}
bool isValue(const Token& t) {
  return t.kind == Token::Kind::Number || t.kind == Token::Kind::String || isBoolWord(t);
}

/// One `"type name" value` of a parameter list.
struct Param {
  std::string type, name;
  std::vector<double> numbers;
  std::vector<std::string> strings;
  std::size_t bools = 0;
  Token at;  ///< the declaration, for messages
};

Param readParam(Lexer& lex, Token decl) {
  Param p;
  std::istringstream words(decl.text);
  std::string extra;
  if (!(words >> p.type >> p.name) || (words >> extra))
    lex.fail(decl, "expected a parameter declaration \"type name\", got \"" + decl.text + "\"");
  p.at = std::move(decl);
  auto take = [&](const Token& t) {
    if (t.kind == Token::Kind::Number) p.numbers.push_back(t.number);
    else if (t.kind == Token::Kind::String) p.strings.push_back(t.text);
    else ++p.bools;
  };
  const Token& v = lex.peek();
  if (v.kind == Token::Kind::LBracket) {
    lex.next();
    while (true) {
      Token t = lex.next();
      if (t.kind == Token::Kind::RBracket) break;
      if (!isValue(t))
        lex.fail(t, "expected a value or `]` in parameter \"" + p.at.text + "\", got " +
                        kindName(t.kind));
      take(t);
    }
  } else if (isValue(v)) {
    take(lex.next());
  } else {
    lex.fail(v, "expected a value for parameter \"" + p.at.text + "\", got " + kindName(v.kind));
  }
  const std::size_t kinds = (p.numbers.empty() ? 0 : 1) + (p.strings.empty() ? 0 : 1) +
                            (p.bools == 0 ? 0 : 1);
  if (kinds > 1) lex.fail(p.at, "parameter \"" + p.at.text + "\" mixes values of different kinds");
  return p;
}

std::vector<Param> readParams(Lexer& lex) {
  std::vector<Param> params;
  while (lex.peek().kind == Token::Kind::String) params.push_back(readParam(lex, lex.next()));
  return params;
}

/// Skips the arguments of a statement this importer does not interpret.
void skipArguments(Lexer& lex) {
  int depth = 0;
  while (true) {
    const Token& t = lex.peek();
    if (t.kind == Token::Kind::End) {
      if (depth > 0) lex.fail(t, "unclosed `[` at the end of the file");
      return;
    }
    if (t.kind == Token::Kind::Word && !isBoolWord(t) && depth == 0) return;
    if (t.kind == Token::Kind::LBracket) ++depth;
    if (t.kind == Token::Kind::RBracket) {
      if (depth == 0) lex.fail(t, "`]` without a matching `[`");
      --depth;
    }
    lex.next();
  }
}

double readNumber(Lexer& lex, const std::string& what) {
  Token t = lex.next();
  if (t.kind != Token::Kind::Number)
    lex.fail(t, "expected a number (" + what + "), got " + kindName(t.kind));
  return t.number;
}

std::string readString(Lexer& lex, const std::string& what) {
  Token t = lex.next();
  if (t.kind != Token::Kind::String)
    lex.fail(t, "expected a string (" + what + "), got " + kindName(t.kind));
  return t.text;
}

/// `n` numbers, optionally inside brackets.
std::vector<double> readNumbers(Lexer& lex, std::size_t n, const std::string& what) {
  const bool bracket = lex.peek().kind == Token::Kind::LBracket;
  if (bracket) lex.next();
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) v.push_back(readNumber(lex, what));
  if (bracket) {
    Token t = lex.next();
    if (t.kind != Token::Kind::RBracket)
      lex.fail(t, "expected `]` after " + std::to_string(n) + " numbers (" + what + ")");
  }
  return v;
}

using Mat4 = glm::dmat4;

struct GraphicsState {
  Mat4 ctm{1.0};
  /// Attribute "shape" defaults, shared between the saved states (AttributeBegin copies a
  /// pointer, not the parameters: deep nesting stays cheap).
  std::shared_ptr<const std::vector<Param>> shapeAttributes = std::make_shared<std::vector<Param>>();
};

struct Parser {
  ImportedCurves out;
  bool allowIncludes = true;
  GraphicsState state;
  std::vector<GraphicsState> attributeStack;
  std::vector<Mat4> transformStack;
  std::map<std::string, Mat4> namedCoordinates;
  bool transformStart = true;  ///< ActiveTransform: do transforms change the start time?
  std::map<std::string, std::vector<ImportedCurve>> objects;
  std::string currentObject;  ///< non-empty inside ObjectBegin/ObjectEnd
  std::map<std::string, std::size_t> skippedShapes;
  std::set<std::string> warnedParams;

  void apply(const Mat4& m) {
    if (transformStart) state.ctm = state.ctm * m;
  }
  void set(const Mat4& m) {
    if (transformStart) state.ctm = m;
  }

  std::size_t totalCurves = 0;  ///< in the scene and in object definitions
  std::size_t totalPoints = 0;
  std::size_t filesRead = 0;

  void emit(ImportedCurve c, Lexer& lex, const Token& at) {
    std::vector<ImportedCurve>& target = currentObject.empty() ? out.curves : objects[currentObject];
    totalCurves += 1;
    totalPoints += c.points.size();
    if (totalCurves > kMaxPbrtCurves || totalPoints > kMaxPbrtPoints)
      lex.fail(at, "more than " + std::to_string(kMaxPbrtCurves) + " curves or " +
                       std::to_string(kMaxPbrtPoints) + " control points");
    target.push_back(std::move(c));
  }

  void parse(std::string_view text, const std::string& file, int depth);
  void statement(Lexer& lex, const Token& word, int depth);
  void curve(Lexer& lex, const Token& at, std::vector<Param> params);
};

Mat4 translateMatrix(const Vec3& d) {
  Mat4 m(1.0);
  m[3] = glm::dvec4(d, 1.0);
  return m;
}

Mat4 scaleMatrix(const Vec3& s) {
  Mat4 m(1.0);
  m[0][0] = s.x;
  m[1][1] = s.y;
  m[2][2] = s.z;
  return m;
}

/// Rotation by `degrees` about `axis` (Rodrigues' formula), as pbrt's Rotate.
Mat4 rotateMatrix(double degrees, Vec3 axis) {
  axis = glm::normalize(axis);
  const double a = degrees * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  Mat4 m(1.0);
  for (int col = 0; col < 3; ++col) {
    Vec3 e(0.0);
    e[col] = 1.0;
    // R e = e cos + (axis x e) sin + axis (axis . e)(1 - cos)
    const Vec3 r = e * c + glm::cross(axis, e) * s + axis * (glm::dot(axis, e) * (1.0 - c));
    m[col] = glm::dvec4(r, 0.0);
  }
  return m;
}

/// pbrt's LookAt: the camera-from-world matrix of a camera at `eye` looking at `look`.
Mat4 lookAtMatrix(const Vec3& eye, const Vec3& look, const Vec3& up, Lexer& lex, const Token& at) {
  const Vec3 dir = look - eye;
  if (glm::length(dir) == 0.0) lex.fail(at, "LookAt: the eye and the look-at point coincide");
  const Vec3 d = glm::normalize(dir);
  const Vec3 right = glm::cross(glm::normalize(up), d);
  if (!(glm::length(right) > 1e-12)) lex.fail(at, "LookAt: `up` is parallel to the view direction");
  const Vec3 r = glm::normalize(right);
  const Vec3 u = glm::cross(d, r);
  Mat4 worldFromCamera(1.0);
  worldFromCamera[0] = glm::dvec4(r, 0.0);
  worldFromCamera[1] = glm::dvec4(u, 0.0);
  worldFromCamera[2] = glm::dvec4(d, 0.0);
  worldFromCamera[3] = glm::dvec4(eye, 1.0);
  return glm::inverse(worldFromCamera);
}

void Parser::parse(std::string_view text, const std::string& file, int depth) {
  Lexer lex(text, file);
  while (true) {
    Token t = lex.next();
    if (t.kind == Token::Kind::End) break;
    if (t.kind != Token::Kind::Word)
      lex.fail(t, std::string("expected a statement keyword, got ") + kindName(t.kind));
    statement(lex, t, depth);
  }
}

void Parser::statement(Lexer& lex, const Token& word, int depth) {
  const std::string& k = word.text;
  if (k == "AttributeBegin" || k == "ObjectBegin") {
    if (k == "ObjectBegin") {
      if (!currentObject.empty()) lex.fail(word, "ObjectBegin inside object `" + currentObject + "`");
      currentObject = readString(lex, "object name");
      if (currentObject.empty()) lex.fail(word, "ObjectBegin: empty object name");
      objects[currentObject].clear();
    }
    if (attributeStack.size() >= kMaxStackDepth) lex.fail(word, "attributes nested too deeply");
    attributeStack.push_back(state);
  } else if (k == "AttributeEnd" || k == "ObjectEnd") {
    if (k == "ObjectEnd") {
      if (currentObject.empty()) lex.fail(word, "ObjectEnd without ObjectBegin");
      currentObject.clear();
    }
    if (attributeStack.empty()) lex.fail(word, k + " without a matching begin");
    state = attributeStack.back();
    attributeStack.pop_back();
  } else if (k == "TransformBegin") {
    if (transformStack.size() >= kMaxStackDepth) lex.fail(word, "transforms nested too deeply");
    transformStack.push_back(state.ctm);
  } else if (k == "TransformEnd") {
    if (transformStack.empty()) lex.fail(word, "TransformEnd without TransformBegin");
    state.ctm = transformStack.back();
    transformStack.pop_back();
  } else if (k == "Identity") {
    set(Mat4(1.0));
  } else if (k == "Translate") {
    const auto v = readNumbers(lex, 3, "Translate x y z");
    apply(translateMatrix({v[0], v[1], v[2]}));
  } else if (k == "Scale") {
    const auto v = readNumbers(lex, 3, "Scale x y z");
    apply(scaleMatrix({v[0], v[1], v[2]}));
  } else if (k == "Rotate") {
    const auto v = readNumbers(lex, 4, "Rotate angle x y z");
    if (Vec3(v[1], v[2], v[3]) == Vec3(0.0)) lex.fail(word, "Rotate: the axis is zero");
    apply(rotateMatrix(v[0], {v[1], v[2], v[3]}));
  } else if (k == "LookAt") {
    const auto v = readNumbers(lex, 9, "LookAt eye look up");
    apply(lookAtMatrix({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[6], v[7], v[8]}, lex, word));
  } else if (k == "Transform" || k == "ConcatTransform") {
    const auto v = readNumbers(lex, 16, k + " m00 .. m33");
    Mat4 m;  // pbrt lists the matrix column by column (translation in the last four)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = v[static_cast<std::size_t>(4 * c + r)];
    if (k == "Transform") set(m);
    else apply(m);
  } else if (k == "CoordinateSystem") {
    namedCoordinates[readString(lex, "coordinate system name")] = state.ctm;
  } else if (k == "CoordSysTransform") {
    Token at = lex.peek();
    const std::string name = readString(lex, "coordinate system name");
    auto it = namedCoordinates.find(name);
    if (it == namedCoordinates.end())
      lex.fail(at, "unknown coordinate system \"" + name + "\"");
    set(it->second);
  } else if (k == "Camera") {
    namedCoordinates["camera"] = glm::inverse(state.ctm);
    skipArguments(lex);
  } else if (k == "WorldBegin") {
    state.ctm = Mat4(1.0);
    namedCoordinates["world"] = state.ctm;
  } else if (k == "ActiveTransform") {
    Token t = lex.next();
    if (t.kind != Token::Kind::Word || (t.text != "StartTime" && t.text != "EndTime" && t.text != "All"))
      lex.fail(t, "ActiveTransform expects StartTime, EndTime or All");
    transformStart = t.text != "EndTime";
  } else if (k == "ObjectInstance") {
    Token at = lex.peek();
    const std::string name = readString(lex, "object name");
    // As in pbrt, instances cannot nest (an object instancing itself would grow while read).
    if (!currentObject.empty())
      lex.fail(at, "ObjectInstance inside the definition of object \"" + currentObject + "\"");
    auto it = objects.find(name);
    if (it == objects.end()) lex.fail(at, "unknown object \"" + name + "\"");
    // Instances place the object's (definition-time transformed) curves with the current CTM.
    const glm::dmat3 lin(state.ctm);
    const double widthScale = std::cbrt(std::abs(glm::determinant(lin)));
    const glm::dmat3 normalMat = glm::transpose(glm::inverse(lin));
    for (ImportedCurve c : it->second) {
      for (Vec3& p : c.points) p = Vec3(state.ctm * glm::dvec4(p, 1.0));
      for (double& r : c.radius.values) r *= widthScale;
      if (c.up != Vec3(0.0)) c.up = glm::normalize(normalMat * c.up);
      emit(std::move(c), lex, at);
    }
  } else if (k == "Include" || k == "Import") {
    Token at = lex.peek();
    const std::string name = readString(lex, k + " file name");
    if (!allowIncludes) lex.fail(at, k + " is not allowed here");
    if (depth + 1 > kMaxIncludeDepth) lex.fail(at, k + " nested more than 32 deep");
    if (++filesRead > kMaxIncludedFiles)
      lex.fail(at, "more than " + std::to_string(kMaxIncludedFiles) + " files included");
    std::filesystem::path p(name);
    if (p.is_relative()) p = std::filesystem::path(lex.file()).parent_path() / p;
    const std::string path = p.lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      lex.fail(at, k + ": file \"" + name + "\" not found (looked for " + path + ")");
    const FileText file = readFileText(path, kMaxPbrtFileBytes);
    if (file.status == FileText::Status::TooLarge) lex.fail(at, k + ": file \"" + name + "\" is too large");
    if (file.status != FileText::Status::Ok) lex.fail(at, k + ": cannot read \"" + path + "\"");
    parse(file.text, path, depth + 1);
  } else if (k == "Attribute") {
    const std::string target = readString(lex, "attribute target");
    std::vector<Param> params = readParams(lex);
    if (target == "shape") {
      // A later value of the same parameter replaces the earlier one.
      auto merged = std::make_shared<std::vector<Param>>();
      for (const Param& old : *state.shapeAttributes) {
        bool replaced = false;
        for (const Param& p : params) replaced = replaced || p.name == old.name;
        if (!replaced) merged->push_back(old);
      }
      for (Param& p : params) merged->push_back(std::move(p));
      state.shapeAttributes = std::move(merged);
    }
  } else if (k == "Shape") {
    Token at = lex.peek();
    const std::string type = readString(lex, "shape type");
    std::vector<Param> params = readParams(lex);
    if (type == "curve") {
      // Shape parameters override Attribute "shape" defaults of the same name.
      for (const Param& a : *state.shapeAttributes) {
        bool given = false;
        for (const Param& p : params) given = given || p.name == a.name;
        if (!given) params.push_back(a);
      }
      curve(lex, at, std::move(params));
    } else {
      ++skippedShapes[type];
    }
  } else {
    skipArguments(lex);
  }
}

const Param* findParam(const std::vector<Param>& params, const std::string& name,
                       const std::vector<std::string>& types, Lexer& lex) {
  const Param* found = nullptr;
  for (const Param& p : params) {
    if (p.name != name) continue;
    bool ok = false;
    for (const std::string& t : types) ok = ok || p.type == t;
    if (!ok)
      lex.fail(p.at, "parameter \"" + name + "\" must have type \"" + types[0] + "\", not \"" +
                         p.type + "\"");
    if (!found) found = &p;
  }
  return found;
}

double singleNumber(const Param& p, Lexer& lex) {
  if (p.numbers.size() != 1)
    lex.fail(p.at, "parameter \"" + p.at.text + "\" expects one number, got " +
                       std::to_string(p.numbers.size() + p.strings.size() + p.bools) + " values");
  return p.numbers[0];
}

std::string singleString(const Param& p, Lexer& lex) {
  if (p.strings.size() != 1)
    lex.fail(p.at, "parameter \"" + p.at.text + "\" expects one string");
  return p.strings[0];
}

void Parser::curve(Lexer& lex, const Token& at, std::vector<Param> params) {
  static const std::set<std::string> kKnown = {"P", "basis", "degree", "type", "width",
                                               "width0", "width1", "N", "splitdepth"};
  for (const Param& p : params)
    if (!kKnown.count(p.name) && warnedParams.insert(p.name).second)
      out.warnings.push_back(lex.file() + ":" + std::to_string(p.at.line) + ":" +
                             std::to_string(p.at.column) + ": parameter \"" + p.at.text +
                             "\" of Shape \"curve\" is ignored");

  ImportedCurve c;
  c.line = at.line;
  const Param* P = findParam(params, "P", {"point3", "point"}, lex);
  if (!P) lex.fail(at, "Shape \"curve\" needs control points \"point3 P\"");
  if (P->numbers.size() % 3 != 0 || P->numbers.empty())
    lex.fail(P->at, "\"point3 P\" needs a multiple of 3 numbers, got " +
                        std::to_string(P->numbers.size() + P->strings.size() + P->bools));
  for (std::size_t i = 0; i + 2 < P->numbers.size(); i += 3)
    c.points.emplace_back(P->numbers[i], P->numbers[i + 1], P->numbers[i + 2]);

  std::string basis = "bezier";
  if (const Param* b = findParam(params, "basis", {"string"}, lex)) {
    basis = singleString(*b, lex);
    if (basis != "bezier" && basis != "bspline")
      lex.fail(b->at, "unknown curve basis \"" + basis + "\" (expected \"bezier\" or \"bspline\")");
  }
  c.basis = basis == "bezier" ? ImportedCurve::Basis::Bezier : ImportedCurve::Basis::BSpline;
  if (const Param* d = findParam(params, "degree", {"integer"}, lex)) {
    const double v = singleNumber(*d, lex);
    if (v != 2.0 && v != 3.0) lex.fail(d->at, "curve degree must be 2 or 3, got " + numberText(v));
    c.degree = static_cast<int>(v);
  }
  const std::size_t n = c.points.size();
  const std::size_t deg = static_cast<std::size_t>(c.degree);
  std::size_t segments = 0;
  if (c.basis == ImportedCurve::Basis::Bezier) {
    if (n < deg + 1 || (n - 1) % deg != 0)
      lex.fail(P->at, "a degree-" + std::to_string(deg) + " Bezier curve needs " +
                          std::to_string(deg) + "k + 1 control points, got " + std::to_string(n));
    segments = (n - 1) / deg;
  } else {
    if (n < deg + 1)
      lex.fail(P->at, "a degree-" + std::to_string(deg) + " B-spline needs at least " +
                          std::to_string(deg + 1) + " control points, got " + std::to_string(n));
    segments = n - deg;
  }

  std::string type = "flat";  // pbrt's default
  const Param* typeParam = findParam(params, "type", {"string"}, lex);
  if (typeParam) {
    type = singleString(*typeParam, lex);
    if (type != "flat" && type != "cylinder" && type != "ribbon")
      lex.fail(typeParam->at,
               "unknown curve type \"" + type + "\" (expected \"flat\", \"cylinder\" or \"ribbon\")");
  }
  c.shape = type == "flat"       ? CurveDesc::Shape::Flat
            : type == "cylinder" ? CurveDesc::Shape::Round
                                 : CurveDesc::Shape::Ribbon;

  double width = 1.0;
  if (const Param* w = findParam(params, "width", {"float"}, lex)) width = singleNumber(*w, lex);
  double w0 = width, w1 = width;
  const Param* w0p = findParam(params, "width0", {"float"}, lex);
  const Param* w1p = findParam(params, "width1", {"float"}, lex);
  if (w0p) w0 = singleNumber(*w0p, lex);
  if (w1p) w1 = singleNumber(*w1p, lex);
  if (w0 < 0.0 || w1 < 0.0 || (w0 == 0.0 && w1 == 0.0))
    lex.fail(w0 < 0.0 && w0p ? w0p->at : (w1p ? w1p->at : at),
             "curve widths must be >= 0 and not both 0, got " + numberText(w0) + " and " +
                 numberText(w1));
  // A zero end width (a pointed tip) becomes 1% of the other: tubes need a positive radius.
  w0 = std::max(w0, 0.01 * w1);
  w1 = std::max(w1, 0.01 * w0);

  // Object space -> world space.
  const Mat4& m = state.ctm;
  if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
    lex.fail(at, "the current transform is projective; curves need an affine transform");
  const glm::dmat3 lin(m);
  const double det = glm::determinant(lin);
  if (!(std::abs(det) > 0.0) || !std::isfinite(det))
    lex.fail(at, "the current transform is singular (determinant " + numberText(det) + ")");
  const double widthScale = std::cbrt(std::abs(det));  // widths scale by the mean stretch
  for (Vec3& p : c.points) {
    p = Vec3(m * glm::dvec4(p, 1.0));
    if (!isFinitePoint(p)) lex.fail(P->at, "a transformed control point is not finite");
  }
  if (w0 == w1) {
    c.radius.kind = RadiusSpec::Kind::Constant;
    c.radius.values = {0.5 * w0 * widthScale};
  } else {
    c.radius.kind = RadiusSpec::Kind::Taper;
    c.radius.values = {0.5 * w0 * widthScale, 0.5 * w1 * widthScale};
  }

  const Param* N = findParam(params, "N", {"normal", "normal3"}, lex);
  if (c.shape == CurveDesc::Shape::Ribbon) {
    if (!N) lex.fail(at, "a \"ribbon\" curve needs normals \"normal N\" at its segment ends");
    if (N->numbers.size() != 3 * (segments + 1))
      lex.fail(N->at, "\"normal N\" needs " + std::to_string(segments + 1) +
                          " normals (one per segment end, " + std::to_string(3 * (segments + 1)) +
                          " numbers), got " + std::to_string(N->numbers.size()) + " numbers");
    // curvetrace ribbons face one `up` vector: the mean of the transformed normals.
    const glm::dmat3 normalMat = glm::transpose(glm::inverse(lin));
    std::vector<Vec3> normals;
    Vec3 sum(0.0);
    for (std::size_t i = 0; i < N->numbers.size(); i += 3) {
      const Vec3 v = normalMat * Vec3(N->numbers[i], N->numbers[i + 1], N->numbers[i + 2]);
      if (glm::length(v) == 0.0) lex.fail(N->at, "a zero normal in \"normal N\"");
      normals.push_back(glm::normalize(v));
      sum += normals.back();
    }
    if (glm::length(sum) < 1e-9) {
      out.warnings.push_back(lex.file() + ":" + std::to_string(at.line) +
                             ": ribbon normals cancel out; using a rotation-minimising frame");
    } else {
      c.up = glm::normalize(sum);
      bool varies = false;
      for (const Vec3& v : normals) varies = varies || glm::dot(v, c.up) < 0.9998;
      if (varies)
        out.warnings.push_back(lex.file() + ":" + std::to_string(at.line) +
                               ": varying ribbon normals approximated by their mean direction");
    }
  } else if (N) {
    if (warnedParams.insert("N for non-ribbon").second)
      out.warnings.push_back(lex.file() + ":" + std::to_string(N->at.line) +
                             ": \"normal N\" applies only to ribbon curves; ignored");
  }
  emit(std::move(c), lex, at);
}

}  // namespace

ImportedCurves parsePbrt(std::string_view text, const std::string& name, bool allowIncludes) {
  Parser p;
  p.out.source = name;
  p.allowIncludes = allowIncludes;
  p.parse(text, name, 0);
  for (const auto& [type, count] : p.skippedShapes)
    p.out.warnings.push_back(name + ": skipped " + std::to_string(count) + " Shape \"" + type +
                             "\" statement(s)");
  return std::move(p.out);
}

ImportedCurves readPbrtFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw PbrtError(path, 0, 0, "file not found or not a regular file");
  const FileText file = readFileText(path, kMaxPbrtFileBytes);
  if (file.status == FileText::Status::TooLarge) throw PbrtError(path, 0, 0, "file is too large");
  if (file.status != FileText::Status::Ok) throw PbrtError(path, 0, 0, "cannot read the file");
  ImportedCurves c = parsePbrt(file.text, path, true);
  if (c.curves.empty()) throw PbrtError(path, 0, 0, "no Shape \"curve\" statements found");
  return c;
}

}  // namespace ct
