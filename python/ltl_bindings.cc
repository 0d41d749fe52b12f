// ltldmp.Formula: a temporal-logic formula compiled once for named signals and constants, and
// evaluated on numpy arrays (one trace or a batch) with the verdict, the exact loss, the soft
// loss and its gradient, through the same C++ evaluator as `ltldmp check` and training.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/name_table.h"
#include "learn/ltl/compile.h"
#include "learn/ltl/evaluate.h"
#include "learn/ltl/parser.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace ltldmp::python {
namespace {

namespace ltl = learn::ltl;

// The Python exception class ltldmp.FormulaError, created in BindLtl. A handle, not a
// py::object: the module keeps the class alive, and a static py::object would be released by
// a C++ destructor after the interpreter has already shut down.
py::handle formula_error;

[[noreturn]] void RaiseFormulaError(const std::string& message, int column,
                                    const std::string& reason) {
  py::object error = formula_error(message);
  error.attr("column") = column + 1;  // 1-based, as printed in the message
  error.attr("reason") = reason;
  PyErr_SetObject(formula_error.ptr(), error.ptr());
  throw py::error_already_set();
}

// The entries of a signals= or constants= dict, in the dict's order.
std::vector<std::pair<std::string, int>> ReadDims(const py::dict& dims, const char* what) {
  std::vector<std::pair<std::string, int>> out;
  for (const auto& [key, value] : dims) {
    if (!py::isinstance<py::str>(key)) {
      throw py::value_error(std::string(what) + ": expected names (str) as keys, got " +
                            py::repr(key).cast<std::string>());
    }
    if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
      throw py::value_error(std::string(what) + "['" + key.cast<std::string>() +
                            "']: expected a dimension (int >= 1), got " +
                            py::repr(value).cast<std::string>());
    }
    out.emplace_back(key.cast<std::string>(), value.cast<int>());
  }
  return out;
}

// One array argument of evaluate(), after its shape is checked.
struct Argument {
  std::string name;
  bool signal = false;
  int slot = 0;
  int dim = 1;
  bool batched = false;
  py::array_t<double> values;
};

// The result of evaluate(). The soft loss and its gradient are computed at once (what training
// needs, in one forward and one adjoint pass); the exact loss and the verdict on first access,
// from the traces kept here, so a training loop that never reads them never pays for them.
class Evaluated {
 public:
  py::object loss, grad;

  Evaluated(std::shared_ptr<const ltl::CompiledFormula> formula, std::vector<ltl::Trace> traces,
            ltl::LossOptions options, int at, bool batched)
      : formula_(std::move(formula)),
        traces_(std::move(traces)),
        options_(options),
        at_(at),
        batched_(batched) {}

  py::object exact_loss() {
    Complete();
    return exact_loss_;
  }
  py::object satisfied() {
    Complete();
    return satisfied_;
  }
  py::object robustness() {
    Complete();
    return robustness_;
  }
  py::object robustness_positive() {
    Complete();
    return positive_;
  }
  py::object robustness_negative() {
    Complete();
    return negative_;
  }

 private:
  void Complete() {
    if (!exact_loss_.is_none()) return;
    const py::ssize_t count = static_cast<py::ssize_t>(traces_.size());
    py::array_t<double> exact(count);
    py::array_t<bool> satisfied(count);
    const bool signed_semantics = options_.semantics != ltl::Semantics::kLoss;
    const bool cumulative = options_.semantics == ltl::Semantics::kCumulative;
    py::array_t<double> robustness(signed_semantics ? count : 0);
    py::array_t<double> positive(cumulative ? count : 0), negative(cumulative ? count : 0);
    {
      py::gil_scoped_release release;
      ltl::Evaluator evaluator(formula_);
      ltl::LossOptions options = options_;
      options.semantics = ltl::Semantics::kLoss;
      options.gamma = 0;
      options.margin = 0;
      for (py::ssize_t b = 0; b < count; ++b) {
        const ltl::Trace& trace = traces_[static_cast<size_t>(b)];
        exact.mutable_data()[b] = evaluator.Loss(trace, options, at_);
        satisfied.mutable_data()[b] = evaluator.Satisfied(trace, at_);
        if (signed_semantics) {
          robustness.mutable_data()[b] = evaluator.Robustness(
              trace, options_, at_, nullptr, cumulative ? positive.mutable_data() + b : nullptr,
              cumulative ? negative.mutable_data() + b : nullptr);
        }
      }
    }
    auto shaped = [&](py::array array) -> py::object {
      return batched_ ? py::object(array) : array.attr("reshape")(py::tuple());
    };
    exact_loss_ = shaped(exact);
    satisfied_ = shaped(satisfied);
    if (signed_semantics) robustness_ = shaped(robustness);
    if (cumulative) {
      positive_ = shaped(positive);
      negative_ = shaped(negative);
    }
    traces_.clear();
  }

  std::shared_ptr<const ltl::CompiledFormula> formula_;
  std::vector<ltl::Trace> traces_;
  ltl::LossOptions options_;
  int at_;
  bool batched_;
  py::object exact_loss_ = py::none();
  py::object satisfied_ = py::none();
  py::object robustness_ = py::none();  // None under the loss semantics
  py::object positive_ = py::none();    // cumulative only
  py::object negative_ = py::none();
};

class Formula {
 public:
  Formula(const std::string& text, const py::dict& signals, const py::dict& constants)
      : text_(text) {
    // Insertion order of the dicts is the order of the signature (Python keeps dict order).
    ltl::Signature signature;
    for (const auto& [name, dim] : ReadDims(signals, "signals")) signature.AddSignal(name, dim);
    for (const auto& [name, dim] : ReadDims(constants, "constants")) {
      signature.AddConstant(name, dim);
    }
    if (signature.signals().empty()) {
      throw py::value_error("signals: expected at least one signal, e.g. signals={\"p\": 2}");
    }
    try {
      compiled_ = ltl::CompiledFormula::Compile(text, signature);
    } catch (const ltl::ParseError& e) {
      RaiseFormulaError(e.what(), e.column(), e.reason());
    } catch (const ltl::CompileError& e) {
      RaiseFormulaError(e.what(), e.column(), e.reason());
    }
  }

  const std::string& text() const { return text_; }
  std::string nnf() const { return compiled_->NnfString(); }

  py::dict Dims(bool signals) const {
    py::dict out;
    const auto& entries =
        signals ? compiled_->signature().signals() : compiled_->signature().constants();
    for (const auto& entry : entries) out[py::str(entry.name)] = entry.dim;
    return out;
  }

  std::string Repr() const {
    return "ltldmp.Formula(" + py::repr(py::str(text_)).cast<std::string>() + ", signals=" +
           py::repr(Dims(true)).cast<std::string>() +
           ", constants=" + py::repr(Dims(false)).cast<std::string>() + ")";
  }

  Evaluated Evaluate(const py::kwargs& kwargs) {
    const Call call = ReadCall(kwargs);
    RequireEveryArray(call.arguments);
    const Batch batch = CheckBatch(call.arguments, call.at);
    std::vector<ltl::Trace> traces = MakeTraces(call.arguments, batch.count);

    std::vector<double> losses(static_cast<size_t>(batch.count));
    std::vector<ltl::Trace> gradients(call.want_grad ? static_cast<size_t>(batch.count) : 0);
    {
      py::gil_scoped_release release;
      ltl::Evaluator& evaluator = Evaluator();
      for (py::ssize_t b = 0; b < batch.count; ++b) {
        const size_t i = static_cast<size_t>(b);
        losses[i] = call.want_grad
                        ? evaluator.LossAndGradient(traces[i], call.options, call.at, &gradients[i])
                        : evaluator.Loss(traces[i], call.options, call.at);
      }
    }

    Evaluated out(compiled_, std::move(traces), call.options, call.at, batch.batched);
    py::array_t<double> loss(batch.count);
    std::copy(losses.begin(), losses.end(), loss.mutable_data());
    out.loss = batch.batched ? py::object(loss) : loss.attr("reshape")(py::tuple());
    out.grad = call.want_grad ? py::object(GradientDict(call.arguments, gradients, batch))
                              : py::object(py::none());
    return out;
  }

 private:
  // The keyword arguments of evaluate(): the options, and the arrays in the given order.
  struct Call {
    ltl::LossOptions options;
    bool want_grad = false;
    int at = 0;
    std::vector<Argument> arguments;
  };

  // The batch of an evaluate() call: `count` traces of `length` samples; `batched` if some
  // array has a batch dimension (else count is 1).
  struct Batch {
    bool batched = false;
    py::ssize_t count = 1;
    py::ssize_t length = -1;
  };

  Call ReadCall(const py::kwargs& kwargs) const {
    Call call;
    for (const auto& [key, value] : kwargs) {
      const std::string name = key.cast<std::string>();
      if (name == "gamma") {
        call.options.gamma = Number(value, name);
      } else if (name == "soft") {
        call.options.normalization = Normalization(value);
      } else if (name == "zeta") {
        call.options.zeta = Number(value, name);
      } else if (name == "false_loss") {
        call.options.false_loss = Number(value, name);
      } else if (name == "margin") {
        call.options.margin = Number(value, name);
      } else if (name == "semantics") {
        call.options.semantics = SemanticsOf(value);
      } else if (name == "temperature") {
        call.options.robustness.temperature = Number(value, name);
      } else if (name == "agm_scale") {
        call.options.robustness.agm_scale = Number(value, name);
      } else if (name == "dgmsr_eps") {
        call.options.robustness.dgmsr_eps = Number(value, name);
      } else if (name == "dgmsr_p") {
        if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value)) {
          throw py::value_error("dgmsr_p: expected an integer in [1, 64], got " +
                                py::repr(value).cast<std::string>());
        }
        const py::int_ p = py::reinterpret_borrow<py::int_>(value);
        if (p < py::int_(1) || p > py::int_(64)) {
          throw py::value_error("dgmsr_p: expected an integer in [1, 64], got " +
                                py::repr(value).cast<std::string>());
        }
        call.options.robustness.dgmsr_p = p.cast<int>();
      } else if (name == "dgmsr_weight") {
        call.options.robustness.dgmsr_weight = Number(value, name);
      } else if (name == "grad") {
        if (!py::isinstance<py::bool_>(value)) {
          throw py::value_error("grad: expected True or False, got " +
                                py::repr(value).cast<std::string>());
        }
        call.want_grad = value.cast<bool>();
      } else if (name == "at") {
        if (!py::isinstance<py::int_>(value)) {
          throw py::value_error("at: expected a sample index (int), got " +
                                py::repr(value).cast<std::string>());
        }
        call.at = value.cast<int>();
      } else {
        call.arguments.push_back(ReadArgument(name, value));
      }
    }
    call.options.Validate();
    return call;
  }

  // Every signal and constant must be given.
  void RequireEveryArray(const std::vector<Argument>& arguments) const {
    const ltl::Signature& signature = compiled_->signature();
    for (const auto* entries : {&signature.signals(), &signature.constants()}) {
      for (const auto& entry : *entries) {
        bool found = false;
        for (const Argument& a : arguments) found = found || a.name == entry.name;
        if (!found) {
          throw py::value_error("missing array '" + entry.name + "' (" +
                                (entries == &signature.signals() ? "a signal" : "a constant") +
                                " of " + Repr() + ")");
        }
      }
    }
  }

  // Every batched argument has the same B, unbatched ones are shared by all; every signal has
  // the same length, with `at` one of its samples.
  static Batch CheckBatch(const std::vector<Argument>& arguments, int at) {
    py::ssize_t batch = -1;
    std::string batch_source;
    py::ssize_t length = -1;
    for (const Argument& a : arguments) {
      if (a.batched) {
        const py::ssize_t b = a.values.shape(0);
        if (batch >= 0 && b != batch) {
          throw py::value_error("batch sizes differ: '" + batch_source + "' has " +
                                std::to_string(batch) + ", '" + a.name + "' has " +
                                std::to_string(b));
        }
        batch = b;
        batch_source = a.name;
      }
      if (a.signal) {
        const py::ssize_t t = a.values.shape(a.values.ndim() - 2);
        if (length >= 0 && t != length) {
          throw py::value_error("signals have different lengths: '" + a.name + "' has " +
                                std::to_string(t) + " samples, others " +
                                std::to_string(length));
        }
        length = t;
      }
    }
    if (length < 1) throw py::value_error("signals: expected at least one sample, got 0");
    if (at < 0 || at >= length) {
      throw py::value_error("at: expected a sample index from 0 to " + std::to_string(length - 1) +
                            ", got " + std::to_string(at));
    }
    Batch out;
    out.batched = batch >= 0;
    out.count = out.batched ? batch : 1;
    out.length = length;
    return out;
  }

  // One trace per batch entry, the unbatched arrays copied into each.
  std::vector<ltl::Trace> MakeTraces(const std::vector<Argument>& arguments,
                                     py::ssize_t count) const {
    const ltl::Signature& signature = compiled_->signature();
    std::vector<ltl::Trace> traces(static_cast<size_t>(count));
    for (py::ssize_t b = 0; b < count; ++b) {
      ltl::Trace& trace = traces[static_cast<size_t>(b)];
      trace.signals.resize(signature.signals().size());
      trace.constants.resize(signature.constants().size());
      for (const Argument& a : arguments) {
        const py::ssize_t index = a.batched ? b : 0;
        if (a.signal) {
          trace.signals[a.slot] = MatrixAt(a.values, index);
        } else {
          trace.constants[a.slot] = VectorAt(a.values, index);
        }
      }
    }
    return traces;
  }

  // d loss / d array for every array argument, shaped like the batch.
  static py::dict GradientDict(const std::vector<Argument>& arguments,
                               const std::vector<ltl::Trace>& gradients, const Batch& batch) {
    py::dict grad;
    for (const Argument& a : arguments) {
      std::vector<py::ssize_t> shape;
      if (batch.batched) shape.push_back(batch.count);
      if (a.signal) shape.push_back(batch.length);
      shape.push_back(a.dim);
      py::array_t<double> g = NewArray(shape);
      for (py::ssize_t b = 0; b < batch.count; ++b) {
        const ltl::Trace& gradient = gradients[static_cast<size_t>(b)];
        if (a.signal) {
          StoreMatrix(gradient.signals[a.slot], b, &g);
        } else {
          StoreVector(gradient.constants[a.slot], b, &g);
        }
      }
      grad[py::str(a.name)] = g;
    }
    return grad;
  }

  static double Number(const py::handle& value, const std::string& name) {
    if (!(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) ||
        py::isinstance<py::bool_>(value)) {
      throw py::value_error(name + ": expected a number, got " +
                            py::repr(value).cast<std::string>());
    }
    return value.cast<double>();
  }

  static ltl::SoftNormalization Normalization(const py::handle& value) {
    const std::string text = py::isinstance<py::str>(value) ? value.cast<std::string>() : "";
    if (const auto* entry = base::FindNamed(ltl::kSoftNormalizationNames, text)) {
      return entry->value;
    }
    throw py::value_error("soft: expected " + base::QuotedNames(ltl::kSoftNormalizationNames) +
                          " (the authors' code's mean or the paper's eq. 11-12 sum), got " +
                          py::repr(value).cast<std::string>());
  }

  static ltl::Semantics SemanticsOf(const py::handle& value) {
    const std::string text = py::isinstance<py::str>(value) ? value.cast<std::string>() : "";
    if (const auto* entry = base::FindNamed(ltl::kSemanticsNames, text)) return entry->value;
    throw py::value_error("semantics: expected " + base::QuotedNames(ltl::kSemanticsNames) +
                          ", got " + py::repr(value).cast<std::string>());
  }

  Argument ReadArgument(const std::string& name, const py::handle& value) const {
    const ltl::Signature& signature = compiled_->signature();
    Argument a;
    a.name = name;
    if (const std::optional<int> slot = signature.FindSignal(name)) {
      a.signal = true;
      a.slot = *slot;
      a.dim = signature.signals()[*slot].dim;
    } else if (const std::optional<int> constant = signature.FindConstant(name)) {
      a.slot = *constant;
      a.dim = signature.constants()[*constant].dim;
    } else {
      std::string known;
      for (const auto& e : signature.signals()) known += (known.empty() ? "" : ", ") + e.name;
      for (const auto& e : signature.constants()) known += (known.empty() ? "" : ", ") + e.name;
      throw py::value_error(
          "unknown argument '" + name +
          "': expected an option (gamma, soft, zeta, false_loss, margin, "
          "semantics, temperature, agm_scale, dgmsr_eps, dgmsr_p, "
          "dgmsr_weight, grad, at) or an array named in the formula's signature (" +
          known + ")");
    }
    a.values = AsFloat64(value, name);
    const py::ssize_t ndim = a.values.ndim();
    const py::ssize_t unbatched = a.signal ? 2 : 1;
    const std::string want = a.signal ? "(T, " + std::to_string(a.dim) + ") or (B, T, " +
                                            std::to_string(a.dim) + ")"
                                      : "(" + std::to_string(a.dim) + ",) or (B, " +
                                            std::to_string(a.dim) + ")";
    if ((ndim != unbatched && ndim != unbatched + 1) || a.values.shape(ndim - 1) != a.dim) {
      throw py::value_error(name + ": expected shape " + want + ", got " +
                            ShapeText(a.values));
    }
    a.batched = ndim == unbatched + 1;
    CheckFinite(a.values, name);
    return a;
  }

  ltl::Evaluator& Evaluator() {
    if (!evaluator_) evaluator_ = std::make_unique<ltl::Evaluator>(compiled_);
    return *evaluator_;
  }

  std::string text_;
  std::shared_ptr<const ltl::CompiledFormula> compiled_;
  // Buffers reused between calls; evaluate() holds the object, and the GIL is released only
  // inside one call, so two Python threads cannot use it at once.
  std::unique_ptr<ltl::Evaluator> evaluator_;
};

}  // namespace

void BindLtl(py::module_& m) {
  formula_error = py::handle(
      PyErr_NewExceptionWithDoc("ltldmp.FormulaError",
                                "A formula that does not parse or does not fit its signals and "
                                "constants. str(error) is the message with the formula and a "
                                "caret; .column is the 1-based column, .reason the bare "
                                "reason. A subclass of ValueError.",
                                PyExc_ValueError, nullptr));
  m.attr("FormulaError") = formula_error;

  py::class_<Evaluated> evaluation(m, "Evaluation",
                        "What Formula.evaluate returns: loss (soft), exact_loss (gamma = 0), "
                        "satisfied (bool) as arrays of shape (B,) for a batch or () for one "
                        "trace, and grad, a dict of d loss / d array shaped like the batch "
                        "(None unless grad=True).");
  evaluation.attr("__module__") = "ltldmp";
  evaluation.def_readonly("loss", &Evaluated::loss, "Soft loss, (B,) or ().")
      .def_property_readonly(
          "exact_loss", &Evaluated::exact_loss,
          "Exact loss (gamma = 0, no margin): zero exactly when the formula holds. Computed on "
          "first access.")
      .def_property_readonly("satisfied", &Evaluated::satisfied,
                             "Boolean verdict, (B,) or (). Computed on first access.")
      .def_property_readonly(
          "robustness", &Evaluated::robustness,
          "Signed robustness under the call's semantics, (B,) or (); None for semantics='loss'. "
          "For 'cumulative', rho+ where it is > 0, else rho-. Computed on first access.")
      .def_property_readonly("robustness_positive", &Evaluated::robustness_positive,
                             "Cumulative robustness' rho+ >= 0 (None for other semantics).")
      .def_property_readonly("robustness_negative", &Evaluated::robustness_negative,
                             "Cumulative robustness' rho- <= 0 (None for other semantics).")
      .def_readonly("grad", &Evaluated::grad,
                    "dict name -> d loss / d array, (B, T, d) for signals and (B, d) for "
                    "constants (no B for one trace); None unless grad=True.")
      .def("__repr__", [](Evaluated& e) {
        return "ltldmp.Evaluation(loss=" + py::repr(e.loss).cast<std::string>() +
               ", exact_loss=" + py::repr(e.exact_loss()).cast<std::string>() +
               ", satisfied=" + py::repr(e.satisfied()).cast<std::string>() + ")";
      });

  py::class_<Formula> formula(m, "Formula", R"doc(
A temporal-logic formula over finite traces, compiled once for its signals and constants.

    f = ltldmp.Formula("G(norm(p - o2)^2 >= 0.1)", signals={"p": 2}, constants={"o2": 2})
    r = f.evaluate(p=traces, o2=centres, gamma=0.005, soft="mean", grad=True)

signals: dict name -> dimension of the time-varying signals (arrays (T, d) or (B, T, d));
constants: dict name -> dimension of the static constants (arrays (d,) or (B, d)).
The syntax and semantics are those of `ltldmp check` (docs/ltl.md). A formula that does not
parse or does not fit raises FormulaError (a ValueError) with .column and a caret message.
)doc");
  formula.attr("__module__") = "ltldmp";
  formula
      .def(py::init<const std::string&, const py::dict&, const py::dict&>(), py::arg("text"),
           py::kw_only(), py::arg("signals"), py::arg("constants") = py::dict())
      .def("__repr__", &Formula::Repr)
      .def_property_readonly("text", &Formula::text, "The formula as written.")
      .def_property_readonly("nnf", &Formula::nnf,
                             "The negation normal form the losses are defined on, as text.")
      .def_property_readonly(
          "signals", [](const Formula& f) { return f.Dims(true); }, "dict name -> dimension.")
      .def_property_readonly(
          "constants", [](const Formula& f) { return f.Dims(false); }, "dict name -> dimension.")
      .def("evaluate", &Formula::Evaluate, R"doc(
evaluate(*, gamma=0.005, soft="mean", zeta=1.0, false_loss=1.0, margin=0.0, semantics="loss",
         temperature=0.005, agm_scale=1.0, dgmsr_eps=1e-8, dgmsr_p=2, dgmsr_weight=1.0, at=0,
         grad=False, **arrays) -> Evaluation

Evaluates the formula at sample `at` of one trace or a batch. Each signal and constant of the
formula is passed by name as a float64 array: signals (T, d) or (B, T, d), constants (d,) or
(B, d); unbatched arrays are shared by every trace of a batch. gamma is the soft max/min
temperature (0: exact), soft the normalisation ("mean": the authors' code, "sum": the paper's
eq. 11-12), zeta the loss of a violated != and of equality in < / >, false_loss the loss of
`false`, margin a robustness margin for the soft loss. semantics "loss" is the paper's loss;
"classical", "lse", "agm", "dgmsr" and "cumulative" are signed robustness semantics (docs/ltl.md;
temperature is lse's, agm_scale agm's, dgmsr_* dgmsr's): .robustness holds the robustness and
.loss the hinge max(0, margin - robustness). With grad=True, .grad holds d loss / d array for
every array. Bad names, shapes, dtypes or NaN raise ValueError.
)doc");
}

}  // namespace ltldmp::python
