#include "learn/ltl/parser.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "base/input_error.h"
#include "base/parse_number.h"
#include "base/quote.h"

namespace ltldmp::learn::ltl {
namespace {

enum class Tok {
  kEnd,
  kNumber,
  kIdent,
  kLParen,
  kRParen,
  kLBracket,
  kRBracket,
  kComma,
  kColon,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kCaret,
  kBang,
  kAmp,
  kBar,
  kArrow,
  kLess,
  kLessEqual,
  kEqual,
  kNotEqual,
  kGreaterEqual,
  kGreater,
};

struct Token {
  Tok kind = Tok::kEnd;
  int column = 0;
  std::string text;
};

std::string Describe(const Token& token) {
  if (token.kind == Tok::kEnd) return "the end of the formula";
  return base::Quote(token.text);
}

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// The end of the number that starts at text[i]: digits, an optional fraction and exponent.
// Throws ParseError for an exponent without digits or a letter right after the number.
size_t NumberEnd(std::string_view text, size_t i) {
  const size_t n = text.size();
  size_t j = i;
  while (j < n && IsDigit(text[j])) ++j;
  if (j < n && text[j] == '.') {
    ++j;
    while (j < n && IsDigit(text[j])) ++j;
  }
  if (j < n && (text[j] == 'e' || text[j] == 'E')) {
    size_t k = j + 1;
    if (k < n && (text[k] == '+' || text[k] == '-')) ++k;
    if (k < n && IsDigit(text[k])) {
      while (k < n && IsDigit(text[k])) ++k;
      j = k;
    } else {
      throw ParseError(text, static_cast<int>(j), "expected digits in the exponent of the number");
    }
  }
  if (j < n && IsIdentStart(text[j])) {
    throw ParseError(
        text, static_cast<int>(j),
        "expected an operator after the number, got '" + std::string(1, text[j]) + "'");
  }
  return j;
}

// The operator or bracket at text[*i] (one or two characters) into `token`; advances *i.
// Throws ParseError for a character that starts no token.
void OperatorToken(std::string_view text, size_t* i, Token* token) {
  const size_t n = text.size();
  const char c = text[*i];
  const char next = *i + 1 < n ? text[*i + 1] : '\0';
  auto two = [&](Tok kind) {
    token->kind = kind;
    token->text = std::string(text.substr(*i, 2));
    *i += 2;
  };
  auto one = [&](Tok kind) {
    token->kind = kind;
    token->text = std::string(1, c);
    *i += 1;
  };
  // clang-format off
  switch (c) {
    case '(': one(Tok::kLParen); break;
    case ')': one(Tok::kRParen); break;
    case '[': one(Tok::kLBracket); break;
    case ']': one(Tok::kRBracket); break;
    case ',': one(Tok::kComma); break;
    case ':': one(Tok::kColon); break;
    case '+': one(Tok::kPlus); break;
    case '*': one(Tok::kStar); break;
    case '/': one(Tok::kSlash); break;
    case '^': one(Tok::kCaret); break;
    case '&': next == '&' ? two(Tok::kAmp) : one(Tok::kAmp); break;
    case '|': next == '|' ? two(Tok::kBar) : one(Tok::kBar); break;
    case '-': next == '>' ? two(Tok::kArrow) : one(Tok::kMinus); break;
    case '!': next == '=' ? two(Tok::kNotEqual) : one(Tok::kBang); break;
    case '<': next == '=' ? two(Tok::kLessEqual) : one(Tok::kLess); break;
    case '>': next == '=' ? two(Tok::kGreaterEqual) : one(Tok::kGreater); break;
    // clang-format on
    case '=':
      if (next == '=') {
        two(Tok::kEqual);
      } else {
        throw ParseError(text, static_cast<int>(*i),
                         "expected '==' for equality, got a single '='");
      }
      break;
    default: {
      const bool printable = std::isprint(static_cast<unsigned char>(c));
      throw ParseError(text, static_cast<int>(*i),
                       printable
                           ? "unexpected character '" + std::string(1, c) + "'"
                           : "unexpected byte " + std::to_string(static_cast<unsigned char>(c)));
    }
  }
}

std::vector<Token> Lex(std::string_view text) {
  std::vector<Token> tokens;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    Token token;
    token.column = static_cast<int>(i);
    if (IsDigit(c) || (c == '.' && i + 1 < n && IsDigit(text[i + 1]))) {
      const size_t j = NumberEnd(text, i);
      token.kind = Tok::kNumber;
      token.text = std::string(text.substr(i, j - i));
      i = j;
    } else if (IsIdentStart(c)) {
      size_t j = i;
      while (j < n && IsIdentChar(text[j])) ++j;
      token.kind = Tok::kIdent;
      token.text = std::string(text.substr(i, j - i));
      i = j;
    } else {
      OperatorToken(text, &i, &token);
    }
    tokens.push_back(std::move(token));
  }
  Token end;
  end.kind = Tok::kEnd;
  end.column = static_cast<int>(n);
  tokens.push_back(end);
  return tokens;
}

// Keywords are reserved and cannot name signals or constants.
bool IsKeyword(const std::string& word) {
  static const char* const kKeywords[] = {
      "true", "false", "X",   "WX",      "G",    "F",          "U",     "W", "R",
      "not",  "and",   "or",  "implies", "next", "always",     "eventually", "until"};
  for (const char* keyword : kKeywords) {
    if (word == keyword) return true;
  }
  return false;
}

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text), tokens_(Lex(text)) {}

  FormulaPtr ParseWhole() {
    FormulaPtr formula = ParseImplication();
    ExpectEnd("a formula operator (&, |, ->, U, W, R)");
    return formula;
  }

  TermPtr ParseWholeTerm() {
    TermPtr term = ParseSum();
    ExpectEnd("an operator (+, -, *, /, ^)");
    return term;
  }

 private:
  // Counts nesting levels (an operator applied, a parenthesis or call opened) so that deep
  // input ends in an error rather than a stack overflow; each level costs a bounded number of
  // stack frames.
  class DepthGuard {
   public:
    explicit DepthGuard(Parser* parser) : parser_(parser) {
      if (++parser_->depth_ > kMaxParseDepth) {
        parser_->Fail("nesting deeper than " + std::to_string(kMaxParseDepth) + " levels");
      }
    }
    ~DepthGuard() { --parser_->depth_; }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;

   private:
    Parser* parser_;
  };

  const Token& Peek(int ahead = 0) const {
    const size_t index = std::min(pos_ + ahead, tokens_.size() - 1);
    return tokens_[index];
  }
  bool PeekIs(Tok kind) const { return Peek().kind == kind; }
  bool PeekWord(const char* word) const { return PeekIs(Tok::kIdent) && Peek().text == word; }
  const Token& Take() {
    const Token& token = tokens_[pos_];
    if (pos_ + 1 < tokens_.size()) ++pos_;
    return token;
  }

  [[noreturn]] void Fail(const std::string& message) const { FailAt(Peek(), message); }
  [[noreturn]] void FailAt(const Token& token, const std::string& message) const {
    throw ParseError(text_, token.column, message);
  }
  [[noreturn]] void Expected(const std::string& what) const {
    Fail("expected " + what + ", got " + Describe(Peek()));
  }

  void Expect(Tok kind, const char* symbol) {
    if (!PeekIs(kind)) Expected(std::string("'") + symbol + "'");
    Take();
  }

  void ExpectEnd(const std::string& what) {
    if (!PeekIs(Tok::kEnd)) Expected(what + " or the end of the formula");
  }

  // --------------------------------------------------------------------------------------
  // Formulas, loosest first.
  // --------------------------------------------------------------------------------------

  FormulaPtr ParseImplication() {
    const int column = Peek().column;
    FormulaPtr lhs = ParseDisjunction();
    if (PeekIs(Tok::kArrow) || PeekWord("implies")) {
      Take();
      DepthGuard guard(this);
      FormulaPtr rhs = ParseImplication();
      return MakeFormula(FormulaKind::kImplies, {std::move(lhs), std::move(rhs)}, {}, column);
    }
    return lhs;
  }

  FormulaPtr ParseDisjunction() {
    const int column = Peek().column;
    std::vector<FormulaPtr> args = {ParseConjunction()};
    while (PeekIs(Tok::kBar) || PeekWord("or")) {
      Take();
      args.push_back(ParseConjunction());
    }
    if (args.size() == 1) return args[0];
    return MakeFormula(FormulaKind::kOr, std::move(args), {}, column);
  }

  FormulaPtr ParseConjunction() {
    const int column = Peek().column;
    std::vector<FormulaPtr> args = {ParseBinaryTemporal()};
    while (PeekIs(Tok::kAmp) || PeekWord("and")) {
      Take();
      args.push_back(ParseBinaryTemporal());
    }
    if (args.size() == 1) return args[0];
    return MakeFormula(FormulaKind::kAnd, std::move(args), {}, column);
  }

  FormulaPtr ParseBinaryTemporal() {
    const int column = Peek().column;
    FormulaPtr lhs = ParseUnary();
    FormulaKind kind;
    if (PeekWord("U") || PeekWord("until")) {
      kind = FormulaKind::kUntil;
    } else if (PeekWord("W")) {
      kind = FormulaKind::kWeakUntil;
    } else if (PeekWord("R")) {
      kind = FormulaKind::kRelease;
    } else {
      return lhs;
    }
    Take();
    Window window;
    if (PeekIs(Tok::kLBracket)) {
      if (kind == FormulaKind::kWeakUntil) Fail("W takes no window; expected a formula");
      window = ParseWindow();
    }
    DepthGuard guard(this);
    FormulaPtr rhs = ParseBinaryTemporal();
    return MakeFormula(kind, {std::move(lhs), std::move(rhs)}, window, column);
  }

  FormulaPtr ParseUnary() {
    const int column = Peek().column;
    FormulaKind kind;
    if (PeekIs(Tok::kBang) || PeekWord("not")) {
      kind = FormulaKind::kNot;
    } else if (PeekWord("X") || PeekWord("next")) {
      kind = FormulaKind::kNext;
    } else if (PeekWord("WX")) {
      kind = FormulaKind::kWeakNext;
    } else if (PeekWord("G") || PeekWord("always")) {
      kind = FormulaKind::kAlways;
    } else if (PeekWord("F") || PeekWord("eventually")) {
      kind = FormulaKind::kEventually;
    } else {
      return ParsePrimary();
    }
    Take();
    DepthGuard guard(this);
    Window window;
    if ((kind == FormulaKind::kAlways || kind == FormulaKind::kEventually) &&
        PeekIs(Tok::kLBracket)) {
      window = ParseWindow();
    }
    FormulaPtr arg = ParseUnary();
    return MakeFormula(kind, {std::move(arg)}, window, column);
  }

  FormulaPtr ParsePrimary() {
    const Token& token = Peek();
    if (PeekWord("true") || PeekWord("false")) {
      Take();
      return MakeConstant(token.text == "true", token.column);
    }
    if (PeekIs(Tok::kLParen)) {
      // `(` opens either a term, as in `(p - o)[0] <= 1`, or a formula, as in `(p <= 1)`.
      // Try the comparison first; if it fails, re-read as a parenthesised formula and report
      // whichever attempt got further into the text.
      DepthGuard guard(this);
      const size_t start = pos_;
      try {
        return ParseComparison();
      } catch (const ParseError& as_comparison) {
        pos_ = start;
        try {
          Take();
          FormulaPtr inner = ParseImplication();
          Expect(Tok::kRParen, ")");
          return inner;
        } catch (const ParseError& as_formula) {
          if (as_comparison.column() > as_formula.column()) throw as_comparison;
          throw;
        }
      }
    }
    if (PeekIs(Tok::kEnd) || PeekIs(Tok::kRParen) || PeekIs(Tok::kAmp) ||
        PeekIs(Tok::kBar) || PeekIs(Tok::kArrow) || PeekIs(Tok::kRBracket) ||
        PeekIs(Tok::kComma)) {
      Expected("a formula");
    }
    if (PeekIs(Tok::kIdent) && IsKeyword(token.text)) {
      Expected("a formula or a term (the keyword '" + token.text + "' cannot start one here)");
    }
    return ParseComparison();
  }

  FormulaPtr ParseComparison() {
    const int column = Peek().column;
    TermPtr lhs = ParseSum();
    Comparison comparison;
    switch (Peek().kind) {
      case Tok::kLess: comparison = Comparison::kLess; break;
      case Tok::kLessEqual: comparison = Comparison::kLessEqual; break;
      case Tok::kEqual: comparison = Comparison::kEqual; break;
      case Tok::kNotEqual: comparison = Comparison::kNotEqual; break;
      case Tok::kGreaterEqual: comparison = Comparison::kGreaterEqual; break;
      case Tok::kGreater: comparison = Comparison::kGreater; break;
      default:
        Expected("a comparison (<, <=, ==, !=, >=, >) after the term");
    }
    Take();
    TermPtr rhs = ParseSum();
    return MakeCompare(std::move(lhs), comparison, std::move(rhs), column);
  }

  Window ParseWindow() {
    const Token& open = Peek();
    Expect(Tok::kLBracket, "[");
    const int lo = ParseCount("the window's lower bound");
    Expect(Tok::kComma, ",");
    const int hi = ParseCount("the window's upper bound");
    Expect(Tok::kRBracket, "]");
    if (lo > hi) {
      FailAt(open, "window [" + std::to_string(lo) + "," + std::to_string(hi) +
                       "]: expected lower bound <= upper bound");
    }
    return Window{lo, hi};
  }

  // A non-negative integer literal (window bounds, indices).
  int ParseCount(const std::string& what) {
    const Token& token = Peek();
    if (!PeekIs(Tok::kNumber)) Expected(what + " (a non-negative integer)");
    for (char c : token.text) {
      if (!IsDigit(c)) Expected(what + " (a non-negative integer)");
    }
    if (token.text.size() > 9)
      FailAt(token, what + " " + base::Quote(token.text) + " is too large");
    Take();
    std::int64_t value = 0;  // at most 9 digits: always fits
    const std::string problem = base::ParseInteger(token.text, 0, 999'999'999, &value);
    LTLDMP_DEMAND(problem.empty());
    return static_cast<int>(value);
  }

  // --------------------------------------------------------------------------------------
  // Terms, loosest first.
  // --------------------------------------------------------------------------------------

  TermPtr ParseSum() {
    TermPtr lhs = ParseProduct();
    while (PeekIs(Tok::kPlus) || PeekIs(Tok::kMinus)) {
      const Token& op = Take();
      TermPtr rhs = ParseProduct();
      lhs = MakeTerm(op.kind == Tok::kPlus ? TermKind::kAdd : TermKind::kSub,
                     {std::move(lhs), std::move(rhs)}, op.column);
    }
    return lhs;
  }

  TermPtr ParseProduct() {
    TermPtr lhs = ParseNegation();
    while (PeekIs(Tok::kStar) || PeekIs(Tok::kSlash)) {
      const Token& op = Take();
      TermPtr rhs = ParseNegation();
      lhs = MakeTerm(op.kind == Tok::kStar ? TermKind::kMul : TermKind::kDiv,
                     {std::move(lhs), std::move(rhs)}, op.column);
    }
    return lhs;
  }

  TermPtr ParseNegation() {
    if (!PeekIs(Tok::kMinus)) return ParsePower();
    const int column = Take().column;
    DepthGuard guard(this);
    const bool bare_number = PeekIs(Tok::kNumber);
    TermPtr arg = ParseNegation();
    // `-2` is the literal -2; `-(2)` and `-2^2` stay negations, as printed by ToString.
    if (bare_number && arg->kind == TermKind::kNumber) {
      return MakeNumber(-arg->numbers[0], column);
    }
    return MakeTerm(TermKind::kNeg, {std::move(arg)}, column);
  }

  TermPtr ParsePower() {
    TermPtr base = ParsePostfix();
    if (!PeekIs(Tok::kCaret)) return base;
    const int column = Take().column;
    double exponent;
    if (PeekIs(Tok::kLParen)) {
      Take();
      exponent = ParseSignedNumber("a constant exponent");
      Expect(Tok::kRParen, ")");
    } else {
      exponent = ParseSignedNumber("a constant exponent");
    }
    return MakePow(std::move(base), exponent, column);
  }

  TermPtr ParsePostfix() {
    TermPtr term = ParsePrimaryTerm();
    while (PeekIs(Tok::kLBracket)) {
      const int column = Take().column;
      const int first = ParseCount("an index");
      if (PeekIs(Tok::kColon)) {
        Take();
        const Token& end_token = Peek();
        const int last = ParseCount("the end of the slice");
        if (last <= first) {
          FailAt(end_token, "slice [" + std::to_string(first) + ":" + std::to_string(last) +
                                "]: expected the end to exceed the start");
        }
        Expect(Tok::kRBracket, "]");
        term = MakeSlice(std::move(term), first, last, column);
      } else {
        Expect(Tok::kRBracket, "]");
        term = MakeIndex(std::move(term), first, column);
      }
    }
    return term;
  }

  TermPtr ParsePrimaryTerm() {
    const Token& token = Peek();
    switch (token.kind) {
      case Tok::kNumber:
        return MakeNumber(ParseSignedNumber("a number"), token.column);
      case Tok::kLBracket: {
        Take();
        std::vector<double> values = {ParseSignedNumber("a number in the vector literal")};
        while (PeekIs(Tok::kComma)) {
          Take();
          values.push_back(ParseSignedNumber("a number in the vector literal"));
        }
        Expect(Tok::kRBracket, "]");
        return MakeVector(std::move(values), token.column);
      }
      case Tok::kLParen: {
        Take();
        DepthGuard guard(this);
        TermPtr inner = ParseSum();
        Expect(Tok::kRParen, ")");
        return inner;
      }
      case Tok::kIdent:
        if (Peek(1).kind == Tok::kLParen) return ParseCall();
        if (IsKeyword(token.text)) {
          Expected("a term (the keyword '" + token.text + "' is not a name)");
        }
        Take();
        return MakeName(token.text, token.column);
      default:
        Expected("a term (a number, a name, a function call, '(' or '[')");
    }
  }

  TermPtr ParseCall() {
    const Token& name = Take();
    DepthGuard guard(this);
    struct Function {
      const char* name;
      TermKind kind;
      size_t arity;
    };
    static const Function kFunctions[] = {
        {"norm", TermKind::kNorm, 1}, {"abs", TermKind::kAbs, 1},
        {"sqrt", TermKind::kSqrt, 1}, {"dot", TermKind::kDot, 2},
        {"dist", TermKind::kDist, 2}, {"d", TermKind::kDiff, 1}};
    const Function* function = nullptr;
    for (const Function& candidate : kFunctions) {
      if (name.text == candidate.name) function = &candidate;
    }
    if (function == nullptr) {
      FailAt(name, "unknown function " + base::Quote(name.text) +
                       " (expected norm, abs, sqrt, dot, dist or d)");
    }
    Expect(Tok::kLParen, "(");
    std::vector<TermPtr> args = {ParseSum()};
    while (PeekIs(Tok::kComma)) {
      Take();
      args.push_back(ParseSum());
    }
    if (args.size() != function->arity) {
      FailAt(name, name.text + " takes " + std::to_string(function->arity) + " argument" +
                       (function->arity == 1 ? "" : "s") + ", got " +
                       std::to_string(args.size()));
    }
    Expect(Tok::kRParen, ")");
    return MakeTerm(function->kind, std::move(args), name.column);
  }

  double ParseSignedNumber(const std::string& what) {
    bool negative = false;
    if (PeekIs(Tok::kMinus)) {
      Take();
      negative = true;
    }
    const Token& token = Peek();
    if (!PeekIs(Tok::kNumber)) Expected(what);
    // The lexer let only digits, a '.' and an exponent through, so the one possible problem is
    // a number beyond the range of a double (overflow, or underflow to zero).
    double value = 0;
    if (!base::ParseFiniteNumber(token.text, &value).empty()) {
      FailAt(token, "number " + base::Quote(token.text) + " is out of the range of a double");
    }
    Take();
    return negative ? -value : value;
  }

  std::string_view text_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

std::string FormatSourceError(std::string_view text, int column, const std::string& message) {
  // A window around the column, escaped: a formula can be 10,000 characters of anything, and
  // the message must stay a few readable lines.
  const base::Excerpt excerpt =
      base::ExcerptAround(text, static_cast<std::size_t>(std::max(column, 0)));
  return "column " + std::to_string(column + 1) + ": " + message + "\n  " + excerpt.text + "\n  " +
         std::string(excerpt.caret, ' ') + "^";
}

ParseError::ParseError(std::string_view text, int column, const std::string& message)
    : base::InputError(FormatSourceError(text, column, message)),
      column_(column),
      reason_(message) {}

FormulaPtr Parse(std::string_view text) { return Parser(text).ParseWhole(); }

TermPtr ParseTerm(std::string_view text) { return Parser(text).ParseWholeTerm(); }

}  // namespace ltldmp::learn::ltl
