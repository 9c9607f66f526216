#pragma once
// Two kinds of failure: CurveError for invalid input (reported to the user with
// the input it concerns), CT_CHECK for programmer errors (broken invariants).

#include <stdexcept>
#include <string>

namespace ct {

/// Invalid curve input. `input` names the constructor argument at fault
/// ("points", "params", "knots", "params/3", ...) so that the scene layer can
/// turn it into a JSON path; it may be empty.
class CurveError : public std::runtime_error {
 public:
  CurveError(std::string input, const std::string& message)
      : std::runtime_error(message), m_input(std::move(input)) {}
  const std::string& input() const { return m_input; }

 private:
  std::string m_input;
};

[[noreturn]] void checkFailed(const char* expr, const char* file, int line);

}  // namespace ct

#define CT_CHECK(expr) ((expr) ? (void)0 : ::ct::checkFailed(#expr, __FILE__, __LINE__))
