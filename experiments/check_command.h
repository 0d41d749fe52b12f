#pragma once
// The `ltldmp check` subcommand: evaluates a temporal-logic formula on a trace read from CSV
// and prints the soft loss (what training minimises), the exact loss (0 exactly when the
// formula holds) and the Boolean verdict, as text or as one line of JSON:
//   ltldmp check --formula TEXT --trace FILE.csv [--let NAME=v1,v2,...]... [--gamma G]
//                [--soft sum|mean] [--zeta Z] [--false-loss C] [--at I] [--json]
//                [--semantics loss|classical|lse|agm|dgmsr|cumulative] [--margin M]
//                [--temperature TAU] [--agm-scale S] [--dgmsr-eps EPS] [--dgmsr-p P]
//                [--dgmsr-weight W]

#include <ostream>
#include <string>
#include <vector>

#include "experiments/command.h"
#include "learn/ltl/evaluate.h"

namespace CLI {
class App;
}  // namespace CLI

namespace ltldmp::experiments {

struct CheckArgs {
  std::string formula;              // formula text (docs/ltl.md)
  std::string trace_path;           // trace CSV (see trace_csv.h)
  std::vector<std::string> lets;    // "NAME=v1,v2,..." constants (see let_constant.h)
  learn::ltl::LossOptions options;  // gamma, normalization, zeta, false_loss
  int at = 0;                       // sample index, 0 <= at < T
  bool json = false;                // one JSON object on one line instead of text
};

// Runs the check. Returns kExitSuccess when the formula was evaluated (satisfied or not),
// kExitUsageError for invalid options or --let arguments, kExitInputError for an unreadable
// or malformed trace, a formula that does not parse or compile against the trace, --at outside
// the trace, or a loss that is not finite. Errors are written to `err` as "error: <message>";
// never throws for bad input.
int RunCheck(const CheckArgs& args, std::ostream& out, std::ostream& err);

// Formats the --json output: {"loss":L,"exact_loss":E,"satisfied":B}, numbers as the shortest
// text that reads back as the same double (experiments/json_output.h), `null` for a value that
// is not finite.
std::string FormatEvaluationJson(const learn::ltl::Evaluation& evaluation);

// Registers the `check` subcommand and its options on `app`. When the command line selects it,
// `*runner` is set to run the check with the parsed arguments; `runner` must outlive `app`'s
// parsing.
void AddCheckCommand(CLI::App& app, CommandRunner* runner);

}  // namespace ltldmp::experiments
