#pragma once
// Binding a parsed formula to the signals and constants of a task. A Signature names the
// time-varying signals (T x dim each) and the static constants (dim each) a formula may use;
// CompiledFormula resolves every name, checks every dimension and slice, and builds the
// negation normal form the loss is defined on. A CompiledFormula is immutable and can be
// shared by threads; evaluation state lives in an Evaluator (see evaluate.h).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/input_error.h"
#include "learn/ltl/ast.h"
#include "learn/ltl/program.h"

namespace ltldmp::learn::ltl {

// Names and dimensions a formula may refer to. Signals and constants share one name space.
class Signature {
 public:
  struct Entry {
    std::string name;
    int dim = 1;
  };
  // Returns the slot of the new entry. Throws base::InputError for an empty or
  // duplicate name or dim < 1.
  int AddSignal(std::string name, int dim);
  int AddConstant(std::string name, int dim);

  const std::vector<Entry>& signals() const { return signals_; }
  const std::vector<Entry>& constants() const { return constants_; }
  std::optional<int> FindSignal(std::string_view name) const;
  std::optional<int> FindConstant(std::string_view name) const;

 private:
  void CheckNew(const std::string& name, int dim) const;
  std::vector<Entry> signals_;
  std::vector<Entry> constants_;
};

// Values for a Signature, in its order: signals[k] is T x dim (one row per sample; every
// signal has the same T >= 1), constants[k] has dim entries. Scalar is double, or
// ceres::Jet for automatic differentiation.
template <typename Scalar>
struct TraceT {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  std::vector<Matrix> signals;
  std::vector<Vector> constants;
  // Number of samples (rows of the first signal); 0 when there is no signal.
  int length() const { return signals.empty() ? 0 : static_cast<int>(signals[0].rows()); }
};
using Trace = TraceT<double>;

// A zero trace shaped for `signature` with `length` samples (also the shape of a gradient).
Trace MakeZeroTrace(const Signature& signature, int length);

// Name-binding and dimension errors: an input error whose message points into the
// formula text with a column and caret, like ParseError, and which keeps the column (0-based)
// and the bare reason as data for callers that present errors their own way.
class CompileError : public base::InputError {
 public:
  CompileError(std::string_view text, int column, const std::string& message);
  int column() const { return column_; }
  const std::string& reason() const { return reason_; }

 private:
  int column_;
  std::string reason_;
};

class CompiledFormula {
 public:
  // Parses and compiles. Throws ParseError or CompileError (unknown name, dimension mismatch
  // such as `p <= [1, 2, 3]` for a 2-D p, slice or index out of range, non-scalar where a
  // scalar is needed).
  static std::shared_ptr<const CompiledFormula> Compile(std::string_view text,
                                                        const Signature& signature);
  // Compiles a tree built in code; `text`, if given, is used to point at errors.
  static std::shared_ptr<const CompiledFormula> Compile(FormulaPtr formula,
                                                        const Signature& signature,
                                                        std::string_view text = {});

  const Signature& signature() const { return signature_; }
  const Formula& formula() const { return *formula_; }
  const FormulaPtr& formula_ptr() const { return formula_; }
  const internal::Program& program() const { return program_; }

  // The negation normal form as formula text (parses; vector negations are expanded into
  // per-component disjunctions).
  std::string NnfString() const;

  // Checks that `trace` fits the signature: shapes, one common T >= 1, finite values.
  // Throws base::InputError naming the signal or constant, sample and component.
  void CheckTrace(const Trace& trace) const;

 private:
  CompiledFormula() = default;
  Signature signature_;
  FormulaPtr formula_;
  internal::Program program_;
};

}  // namespace ltldmp::learn::ltl
