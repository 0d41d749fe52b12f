#pragma once
// Text -> parse tree for the temporal-logic syntax of docs/ltl.md ("Language"):
//   atoms      term (< <= == != >= >) term, true, false
//   unary      ! X WX G F G[a,b] F[a,b]         (words: not next always eventually)
//   binary     U W R U[a,b] R[a,b], right assoc  (word: until)
//   then       &  (and), then | (or), then -> (implies, right associative)
//   terms      numbers, [v0, v1, ...], names, x[k], x[a:b], + - * /, unary -, x ^ c,
//              norm abs sqrt dot dist d
// A chain of one connective (`a & b & c`) is one n-ary node. Errors throw ParseError, whose
// message names the 1-based column, shows the text with a caret and says what was expected.

#include <stdexcept>
#include <string>
#include <string_view>

#include "base/input_error.h"
#include "learn/ltl/ast.h"

namespace ltldmp::learn::ltl {

class ParseError : public base::InputError {
 public:
  // `column` is 0-based; `what()` reads
  //   "column 7: expected ')', got '&'\n  G(p & q\n        ^"
  ParseError(std::string_view text, int column, const std::string& message);
  int column() const { return column_; }
  const std::string& reason() const { return reason_; }

 private:
  int column_;
  std::string reason_;
};

// Parses a whole formula. Throws ParseError on any syntax error, including trailing text,
// window bounds with lo > hi, slices with first >= last and nesting deeper than kMaxDepth.
FormulaPtr Parse(std::string_view text);

// Parses a term alone (e.g. `norm(p - o)`); same errors.
TermPtr ParseTerm(std::string_view text);

// Parentheses and operators nest at most this deep; deeper input is a ParseError, so that
// hostile input cannot overflow the stack.
inline constexpr int kMaxParseDepth = 256;

// Formats an error in the ParseError style: "column C: message", the text, and a caret. A long
// text is shown as a window around the column (base::ExcerptAround) and bytes a terminal
// cannot print are escaped (\xNN), so the caret stays under the column and the message short.
// Used by later stages (name binding, dimension checks) so that every formula error looks
// the same.
std::string FormatSourceError(std::string_view text, int column, const std::string& message);

}  // namespace ltldmp::learn::ltl
