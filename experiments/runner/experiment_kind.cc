#include "experiments/runner/experiment_kind.h"

#include <set>
#include <stdexcept>

#include "base/check.h"

namespace ltldmp::experiments::runner {
namespace {

bool IsIdentifier(const std::string& name) {
  if (name.empty() || name.front() < 'a' || name.front() > 'z') return false;
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

// A malformed kind is a bug in its code, found when the kinds are registered.
[[noreturn]] void Bad(const ExperimentKind& kind, const std::string& message) {
  base::internal::DemandFailed(__FILE__, __LINE__, "a well-formed experiment kind",
                               "experiment kind '" + kind.name + "': " + message);
}

SourceLocation DefaultLocation(const ExperimentKind& kind, const SettingSpec& spec) {
  return SourceLocation{"", 0, 0,
                        "the default of setting '" + spec.name + "' of kind '" + kind.name + "'"};
}

}  // namespace

RunContext::RunContext(std::string id, int index, std::filesystem::path output_dir,
                       ProgressCallback progress)
    : id_(std::move(id)),
      index_(index),
      output_dir_(std::move(output_dir)),
      progress_(std::move(progress)) {}

const std::filesystem::path& RunContext::output_dir() const {
  if (!created_) {
    std::filesystem::create_directories(output_dir_);
    created_ = true;
  }
  return output_dir_;
}

void RunContext::ReportProgress(double fraction, const std::string& text) const {
  if (progress_) progress_(fraction, text);
}

bool IsReservedColumn(const std::string& name) {
  return name == kRunColumn || name == kSecondsColumn || name == kStatusColumn ||
         name == kFailureColumn || name == kCommitColumn || name == kBuildColumn ||
         name == kCpuColumn;
}

void ValidateKind(const ExperimentKind& kind) {
  if (!IsIdentifier(kind.name)) Bad(kind, "name: expected [a-z][a-z0-9_]*");
  if (!kind.run) Bad(kind, "run: expected a function, got none");
  std::set<std::string> names;
  for (const SettingSpec& spec : kind.settings) {
    if (!IsIdentifier(spec.name)) {
      Bad(kind, "setting name '" + spec.name + "': expected [a-z][a-z0-9_]*");
    }
    if (IsReservedColumn(spec.name)) {
      Bad(kind, "setting name '" + spec.name + "' is a column the runner adds");
    }
    if (!names.insert(spec.name).second) Bad(kind, "setting '" + spec.name + "' is declared twice");
    try {
      SettingSpec unrestricted = spec;
      unrestricted.choices.clear();
      for (const std::string& choice : spec.choices) {
        ParseSettingValue(unrestricted, choice, true,
                          SourceLocation{"", 0, 0, "choice of setting '" + spec.name + "'"});
      }
      ParseSettingValue(spec, spec.default_value, true, DefaultLocation(kind, spec));
    } catch (const ConfigError& e) {
      Bad(kind, e.what());
    }
  }
  std::set<std::string> metrics;
  for (const std::string& metric : kind.metrics) {
    if (metric.empty() || IsReservedColumn(metric) || names.count(metric) > 0 ||
        !metrics.insert(metric).second) {
      Bad(kind, "metric '" + metric + "': expected a unique name that is not a setting or " +
                    "one of run, seconds, status, failure, commit, build, cpu");
    }
  }
}

void ValidateKinds(const std::vector<ExperimentKind>& kinds) {
  std::set<std::string> names;
  for (const ExperimentKind& kind : kinds) {
    ValidateKind(kind);
    if (!names.insert(kind.name).second) Bad(kind, "two kinds have this name");
  }
}

const ExperimentKind* FindKind(const std::vector<ExperimentKind>& kinds, const std::string& name) {
  for (const ExperimentKind& kind : kinds) {
    if (kind.name == name) return &kind;
  }
  return nullptr;
}

const SettingSpec* FindSetting(const ExperimentKind& kind, const std::string& name) {
  for (const SettingSpec& spec : kind.settings) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

Settings::Entry DefaultEntry(const ExperimentKind& kind, const SettingSpec& spec) {
  const SourceLocation location = DefaultLocation(kind, spec);
  return Settings::Entry{spec.name, spec.type,
                         ParseSettingValue(spec, spec.default_value, true, location), location};
}

}  // namespace ltldmp::experiments::runner
