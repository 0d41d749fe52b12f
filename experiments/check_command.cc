#include "experiments/check_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <utility>

#include "base/format_number.h"
#include "base/name_table.h"
#include "experiments/enum_option.h"
#include "experiments/json_output.h"
#include "experiments/let_constant.h"
#include "experiments/trace_csv.h"
#include "learn/ltl/compile.h"

namespace ltldmp::experiments {
namespace {

namespace ltl = learn::ltl;

// Shortest text that reads back as the same double: exact and readable ("0.5", not
// "0.50000000000000000").
std::string Shortest(double value) { return base::FormatShortest(value); }

std::string NormalizationName(ltl::SoftNormalization normalization) {
  return std::string(base::NameOf(ltl::kSoftNormalizationNames, normalization));
}

// LossOptions::Validate names struct fields ("LossOptions.false_loss: ..."); on the command
// line the user typed an option, so name that too.
std::string WithOptionName(const std::string& message) {
  static const std::pair<const char*, const char*> kOptionOfField[] = {
      {"LossOptions.gamma", "--gamma"},
      {"LossOptions.normalization", "--soft"},
      {"LossOptions.zeta", "--zeta"},
      {"LossOptions.false_loss", "--false-loss"},
      {"LossOptions.margin", "--margin"},
      {"RobustnessParameters.temperature", "--temperature"},
      {"RobustnessParameters.agm_scale", "--agm-scale"},
      {"RobustnessParameters.dgmsr_eps", "--dgmsr-eps"},
      {"RobustnessParameters.dgmsr_p", "--dgmsr-p"},
      {"RobustnessParameters.dgmsr_weight", "--dgmsr-weight"},
  };
  for (const auto& [field, option] : kOptionOfField) {
    if (message.rfind(field, 0) == 0) return std::string(option) + ": " + message;
  }
  return message;
}

std::string DescribeSignals(const TraceData& data) {
  std::string text;
  for (const ltl::Signature::Entry& signal : data.signature.signals()) {
    text += (text.empty() ? "" : ", ") + signal.name + " (" + std::to_string(signal.dim) + "-D)";
  }
  return text;
}

std::string DescribeConstants(const std::vector<LetConstant>& constants) {
  if (constants.empty()) return "none";
  std::string text;
  for (const LetConstant& constant : constants) {
    text += (text.empty() ? "" : ", ") + constant.name + " = [";
    for (size_t k = 0; k < constant.values.size(); ++k) {
      text += (k == 0 ? "" : ", ") + Shortest(constant.values[k]);
    }
    text += "]";
  }
  return text;
}

// The options line's words for the semantics and the parameters it reads (nothing for the
// default, so that the loss semantics prints what it always printed).
std::string SemanticsOptions(const ltl::LossOptions& options) {
  const ltl::RobustnessParameters& p = options.robustness;
  std::string text = options.margin != 0 ? ", margin " + Shortest(options.margin) : "";
  if (options.semantics == ltl::Semantics::kLoss) return text;
  text += ", semantics " + std::string(base::NameOf(ltl::kSemanticsNames, options.semantics));
  switch (options.semantics) {
    case ltl::Semantics::kLse:
      text += ", temperature " + Shortest(p.temperature);
      break;
    case ltl::Semantics::kAgm:
      text += ", agm-scale " + Shortest(p.agm_scale);
      break;
    case ltl::Semantics::kDgmsr:
      text += ", dgmsr-eps " + Shortest(p.dgmsr_eps) + ", dgmsr-p " + std::to_string(p.dgmsr_p) +
              ", dgmsr-weight " + Shortest(p.dgmsr_weight);
      break;
    default:
      break;
  }
  return text;
}

void PrintText(const CheckArgs& args, const ltl::CompiledFormula& formula, const TraceData& data,
               const std::vector<LetConstant>& constants, const ltl::Evaluation& evaluation,
               std::ostream& out) {
  const ltl::LossOptions& options = args.options;
  const bool signed_semantics = options.semantics != ltl::Semantics::kLoss;
  out << "formula     " << args.formula << "\n"
      << "nnf         " << formula.NnfString() << "\n"
      << "trace       " << args.trace_path << ": T = " << data.trace.length()
      << " samples; signals " << DescribeSignals(data) << "\n"
      << "constants   " << DescribeConstants(constants) << "\n"
      << "options     at " << args.at << ", gamma " << Shortest(options.gamma) << ", soft "
      << NormalizationName(options.normalization) << ", zeta " << Shortest(options.zeta)
      << ", false-loss " << Shortest(options.false_loss) << SemanticsOptions(options) << "\n";
  if (signed_semantics) {
    out << "robustness  " << Shortest(evaluation.robustness);
    if (options.semantics == ltl::Semantics::kCumulative) {
      out << " (rho+ " << Shortest(evaluation.robustness_positive) << ", rho- "
          << Shortest(evaluation.robustness_negative) << ")";
    }
    out << "\n";
  }
  out << (signed_semantics ? "hinge loss  " : "soft loss   ") << Shortest(evaluation.loss) << "\n"
      << "exact loss  " << Shortest(evaluation.exact_loss) << "\n"
      << "verdict     " << (evaluation.satisfied ? "satisfied" : "violated") << "\n";
}

}  // namespace

std::string FormatEvaluationJson(const ltl::Evaluation& evaluation) {
  JsonObject object{{"loss", evaluation.loss},
                    {"exact_loss", evaluation.exact_loss},
                    {"satisfied", evaluation.satisfied}};
  // The signed semantics add their robustness (and cumulative its two parts); the loss
  // semantics prints exactly what it always printed.
  if (!std::isnan(evaluation.robustness)) object.emplace_back("robustness", evaluation.robustness);
  if (!std::isnan(evaluation.robustness_positive)) {
    object.emplace_back("robustness_positive", evaluation.robustness_positive);
    object.emplace_back("robustness_negative", evaluation.robustness_negative);
  }
  return FormatJson(object);
}

int RunCheck(const CheckArgs& args, std::ostream& out, std::ostream& err) {
  // Problems with the command line itself come first, before any file is read.
  std::vector<LetConstant> constants;
  try {
    args.options.Validate();
  } catch (const std::exception& e) {
    return ReportError(err, WithOptionName(e.what()), kExitUsageError);
  }
  try {
    for (const std::string& let : args.lets) constants.push_back(ParseLetConstant(let));
  } catch (const std::exception& e) {
    return ReportError(err, e.what(), kExitUsageError);
  }

  try {
    TraceData data = ReadTraceCsv(args.trace_path);
    AddLetConstants(constants, args.trace_path, &data);
    // ParseError and CompileError messages already hold the column and a caret line.
    const auto formula = ltl::CompiledFormula::Compile(args.formula, data.signature);
    const int length = data.trace.length();
    if (args.at < 0 || args.at >= length) {
      return ReportError(
          err,
          "--at " + std::to_string(args.at) +
              " is outside the trace: expected 0 <= at < T = " + std::to_string(length) +
              " (the number of samples in " + args.trace_path + "), got " + std::to_string(args.at),
          kExitInputError);
    }
    ltl::Evaluator evaluator(formula);
    const ltl::Evaluation evaluation = evaluator.Evaluate(data.trace, args.options, args.at);
    if (args.json) {
      out << FormatEvaluationJson(evaluation) << "\n";
    } else {
      PrintText(args, *formula, data, constants, evaluation, out);
    }
    if (!std::isfinite(evaluation.exact_loss) ||
        (!std::isfinite(evaluation.loss) && args.options.semantics == ltl::Semantics::kLoss)) {
      // Reported, not hidden: huge trace values can overflow a difference or a square.
      return ReportError(
          err,
          "the loss is not finite (soft " + Shortest(evaluation.loss) + ", exact " +
              Shortest(evaluation.exact_loss) +
              "): expected finite losses; are the trace values or constants too large?",
          kExitInputError);
    }
    return kExitSuccess;
  } catch (const std::exception& e) {
    return ReportError(err, e);
  }
}

void AddCheckCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<CheckArgs>();
  const ltl::LossOptions defaults;
  CLI::App* check = app.add_subcommand(
      "check",
      "Evaluate a temporal-logic formula on a trace CSV: print the soft loss (what training "
      "minimises), the exact loss (0 exactly when the formula holds) and the verdict.");

  check
      ->add_option("--formula", args->formula,
                   "The formula, e.g. 'G(p[1] >= 0.25 & p[1] <= 0.75)'. Names are the trace's "
                   "signals and the --let constants; syntax below.")
      ->required()
      ->type_name("TEXT");
  check
      ->add_option("--trace", args->trace_path,
                   "Trace CSV: a header row, then one row per sample t = 0..T-1. Column 'p' is "
                   "a scalar signal p; columns 'p.0,p.1,...' make the vector signal p.")
      ->required()
      ->type_name("FILE.csv");
  check
      ->add_option("--let", args->lets,
                   "A constant the formula may use, of dimension = number of values, e.g. "
                   "o2=0.5,0.5. Repeat for more constants.")
      ->type_name("NAME=v1,v2,...")
      // One value per occurrence: `--let a=1 b=2` must fail on `b=2`, not take it as a let.
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  check
      ->add_option("--gamma", args->options.gamma,
                   "Temperature of the soft max/min, >= 0; 0 gives the exact max/min.")
      ->type_name("G")
      ->default_str(Shortest(defaults.gamma));
  AddEnumOption(check, "--soft", &args->options.normalization, ltl::kSoftNormalizationNames,
                "Soft max normalisation: 'sum' = gamma*ln(sum exp(x/gamma)) (paper eq. 11-12), "
                "'mean' = gamma*ln(mean exp(x/gamma)) (the authors' code; a soft max of zeros "
                "is 0).");
  check
      ->add_option("--zeta", args->options.zeta,
                   "Loss of a violated '!=' and of equality in '<' and '>', > 0.")
      ->type_name("Z")
      ->default_str(Shortest(defaults.zeta));
  check
      ->add_option("--false-loss", args->options.false_loss,
                   "Loss of 'false' and of a minimum over an empty set (e.g. F over an empty "
                   "window), > 0.")
      ->type_name("C")
      ->default_str(Shortest(defaults.false_loss));
  AddEnumOption(check, "--semantics", &args->options.semantics, ltl::kSemanticsNames,
                "Quantitative semantics: 'loss' is the paper's loss (the soft loss above); the "
                "others are signed robustness (> 0 when the formula holds, by how much), printed "
                "with the hinge loss max(0, margin - robustness). docs/ltl.md has the equations.");
  check
      ->add_option("--margin", args->options.margin,
                   "Robustness margin, >= 0: with 'loss' the orders must hold by it; with a "
                   "signed semantics the hinge loss is max(0, margin - robustness).")
      ->type_name("M")
      ->default_str(Shortest(defaults.margin));
  check
      ->add_option("--temperature", args->options.robustness.temperature,
                   "lse: temperature tau of the log-sum-exp min/max, > 0.")
      ->type_name("TAU")
      ->default_str(Shortest(defaults.robustness.temperature));
  check
      ->add_option("--agm-scale", args->options.robustness.agm_scale,
                   "agm: an atom's robustness r enters as clamp(r / scale, -1, 1), > 0.")
      ->type_name("S")
      ->default_str(Shortest(defaults.robustness.agm_scale));
  check->add_option("--dgmsr-eps", args->options.robustness.dgmsr_eps, "dgmsr: eps, > 0.")
      ->type_name("EPS")
      ->default_str(Shortest(defaults.robustness.dgmsr_eps));
  check
      ->add_option("--dgmsr-p", args->options.robustness.dgmsr_p,
                   "dgmsr: p, an integer in [1, 64].")
      ->type_name("P")
      ->default_str(std::to_string(defaults.robustness.dgmsr_p));
  check
      ->add_option("--dgmsr-weight", args->options.robustness.dgmsr_weight,
                   "dgmsr: the weight of every argument, > 0.")
      ->type_name("W")
      ->default_str(Shortest(defaults.robustness.dgmsr_weight));
  check->add_option("--at", args->at, "Sample index the formula is evaluated at, 0 <= I < T.")
      ->type_name("I")
      ->default_str("0");
  check->add_flag(
      "--json", args->json,
      "Print one JSON object on one line, {\"loss\":L,\"exact_loss\":E,"
      "\"satisfied\":true|false} (a signed --semantics adds \"robustness\", cumulative also "
      "\"robustness_positive\" and \"robustness_negative\"), numbers as the shortest text that "
      "reads back as the "
      "same double.");

  check->footer(
      "Formula syntax: comparisons < <= == != >= > between terms, true, false; ! & | -> "
      "(also not and or implies); temporal X (next) WX (weak next) G (always) F (eventually) "
      "U (until) W (weak until) R (release), bounded G[a,b] F[a,b] U[a,b] R[a,b] in samples. "
      "Terms: numbers, [0.2, 0.3], names, p[1], p[0:2], + - * / ^, norm abs sqrt dot dist, "
      "d(x) = x_t - x_(t-1).\n"
      "\n"
      "Example, the paper's 'avoid' spec with object o2 at (0.5, 0.5):\n"
      "  ltldmp check --formula 'G(norm(p - o2)^2 >= 0.1)' --let o2=0.5,0.5 \\\n"
      "      --trace experiments/examples/avoid_demo.csv\n"
      "\n"
      "Exit status: 0 evaluated (satisfied or not), 1 bad input (trace file, formula, --at), "
      "2 bad command line.");

  check->callback([args, runner] {
    *runner = [args](std::ostream& out, std::ostream& err) { return RunCheck(*args, out, err); };
  });
}

}  // namespace ltldmp::experiments
