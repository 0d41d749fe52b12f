#include "experiments/figures/figures_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "experiments/runner/config_error.h"

namespace ltldmp::experiments::figures {
namespace {

using runner::SourceLocation;
using runner::ThrowConfigError;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  SourceLocation At(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    return {file_, mark.line + 1, mark.column + 1, ""};
  }

  std::string Scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) ThrowConfigError(At(node), what, "a text or number", Kind(node));
    return node.Scalar();
  }

  int Int(const YAML::Node& node, const std::string& what) const {
    const std::string text = Scalar(node, what);
    try {
      size_t used = 0;
      const int value = std::stoi(text, &used);
      if (used == text.size() && value >= 0) return value;
    } catch (const std::exception&) {
    }
    ThrowConfigError(At(node), what, "an integer >= 0", runner::Quote(text));
  }

  std::vector<std::string> List(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence() || node.size() == 0) {
      ThrowConfigError(At(node), what, "a non-empty list", Kind(node));
    }
    std::vector<std::string> values;
    for (const YAML::Node& item : node) values.push_back(Scalar(item, what + " entry"));
    return values;
  }

  static std::string Kind(const YAML::Node& node) {
    switch (node.Type()) {
      case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
      case YAML::NodeType::Sequence: return "a list";
      case YAML::NodeType::Map: return "a map";
      default: return "nothing";
    }
  }

 private:
  std::string file_;
};

FigureType ParseType(const Reader& reader, const YAML::Node& node) {
  const std::string text = reader.Scalar(node, "type");
  if (text == "one_shot") return FigureType::kOneShot;
  if (text == "elaboration") return FigureType::kElaboration;
  if (text == "loss_curve") return FigureType::kLossCurve;
  if (text == "pose_dimensions") return FigureType::kPoseDimensions;
  if (text == "spill_chart") return FigureType::kSpillChart;
  ThrowConfigError(reader.At(node), "type",
                   "one of one_shot, elaboration, loss_curve, pose_dimensions, spill_chart",
                   runner::Quote(text));
}

FigureEntry ParseEntry(const Reader& reader, const YAML::Node& node,
                       const std::filesystem::path& folder) {
  if (!node.IsMap()) ThrowConfigError(reader.At(node), "figure", "a map", Reader::Kind(node));
  FigureEntry entry;
  entry.where = reader.At(node).ToString();
  std::set<std::string> seen;
  for (const auto& item : node) {
    const std::string key = reader.Scalar(item.first, "key");
    const YAML::Node& value = item.second;
    if (!seen.insert(key).second) {
      ThrowConfigError(reader.At(item.first), "key '" + key + "'", "each key once", "a repeat");
    }
    if (key == "name") {
      entry.name = reader.Scalar(value, "name");
    } else if (key == "type") {
      entry.type = ParseType(reader, value);
    } else if (key == "experiment") {
      entry.experiment = folder / reader.Scalar(value, "experiment");
    } else if (key == "seed") {
      entry.seed = reader.Int(value, "seed");
    } else if (key == "learned_mode") {
      entry.learned_mode = reader.Scalar(value, "learned_mode");
    } else if (key == "task") {
      entry.task = reader.Scalar(value, "task");
    } else if (key == "metric") {
      entry.metric = reader.Scalar(value, "metric");
    } else if (key == "modes") {
      entry.modes = reader.List(value, "modes");
    } else if (key == "draw") {
      entry.draw = reader.List(value, "draw");
      for (const std::string& what : entry.draw) {
        if (!ParseDrawItem(what)) {
          ThrowConfigError(reader.At(value), "draw entry",
                           "avoid:<object>:<radius>, patrol:<object> or steady:<low>:<high>",
                           runner::Quote(what));
        }
      }
    } else if (key == "title") {
      entry.title = reader.Scalar(value, "title");
    } else {
      ThrowConfigError(reader.At(item.first), "figure key",
                       "one of name, type, experiment, seed, learned_mode, task, metric, modes, "
                       "draw, title",
                       runner::Quote(key));
    }
  }
  auto require = [&](bool present, const char* key) {
    if (!present) ThrowConfigError(reader.At(node), std::string("figure key '") + key + "'",
                                   "present", "none");
  };
  require(!entry.name.empty(), "name");
  require(seen.count("type") == 1, "type");
  require(!entry.experiment.empty(), "experiment");
  if (entry.type == FigureType::kLossCurve || entry.type == FigureType::kPoseDimensions) {
    require(!entry.task.empty(), "task");
  }
  if (entry.type == FigureType::kLossCurve || entry.type == FigureType::kSpillChart) {
    require(!entry.modes.empty(), "modes");
  }
  return entry;
}

}  // namespace

std::optional<DrawItem> ParseDrawItem(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ':');) parts.push_back(part);
  auto number = [](const std::string& field, double* value) {
    try {
      size_t used = 0;
      *value = std::stod(field, &used);
      return used == field.size() && std::isfinite(*value);
    } catch (const std::exception&) {
      return false;
    }
  };
  auto object = [](const std::string& name) {
    return name == "o1" || name == "o2" || name == "o3" || name == "start" || name == "goal";
  };
  DrawItem item;
  if (parts.size() == 3 && parts[0] == "avoid" && object(parts[1]) && number(parts[2], &item.a) &&
      item.a > 0) {
    item.kind = DrawItem::kAvoid;
    item.object = parts[1];
    return item;
  }
  if (parts.size() == 2 && parts[0] == "patrol" && object(parts[1])) {
    item.kind = DrawItem::kPatrol;
    item.object = parts[1];
    return item;
  }
  if (parts.size() == 3 && parts[0] == "steady" && number(parts[1], &item.a) &&
      number(parts[2], &item.b) && item.a < item.b) {
    item.kind = DrawItem::kSteady;
    return item;
  }
  return std::nullopt;
}

FiguresConfig ParseFiguresConfig(const std::string& text, const std::filesystem::path& file) {
  const Reader reader(file.string());
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowConfigError({file.string(), e.mark.line + 1, e.mark.column + 1, ""}, "YAML",
                     "well-formed YAML", e.msg);
  }
  if (!root.IsMap()) ThrowConfigError(reader.At(root), "figures file", "a map", Reader::Kind(root));
  FiguresConfig config;
  std::set<std::string> names;
  bool have_figures = false;
  for (const auto& item : root) {
    const std::string key = reader.Scalar(item.first, "key");
    if (key == "name") {
      config.name = reader.Scalar(item.second, "name");
    } else if (key == "formats") {
      config.formats = reader.List(item.second, "formats");
      for (const std::string& format : config.formats) {
        if (format != "png" && format != "svg" && format != "pdf") {
          ThrowConfigError(reader.At(item.second), "formats entry", "png, svg or pdf",
                           runner::Quote(format));
        }
      }
    } else if (key == "figures") {
      if (!item.second.IsSequence() || item.second.size() == 0) {
        ThrowConfigError(reader.At(item.second), "figures", "a non-empty list",
                         Reader::Kind(item.second));
      }
      have_figures = true;
      for (const YAML::Node& node : item.second) {
        FigureEntry entry = ParseEntry(reader, node, file.parent_path());
        if (!names.insert(entry.name).second) {
          ThrowConfigError(reader.At(node), "figure name", "unique names",
                           runner::Quote(entry.name));
        }
        config.figures.push_back(std::move(entry));
      }
    } else {
      ThrowConfigError(reader.At(item.first), "key", "one of name, formats, figures",
                       runner::Quote(key));
    }
  }
  if (!have_figures) ThrowConfigError(reader.At(root), "key 'figures'", "present", "none");
  if (config.name.empty()) config.name = file.stem().string();
  return config;
}

FiguresConfig LoadFiguresConfig(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw runner::ConfigError(file.string() + ": cannot read the figures file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseFiguresConfig(text.str(), file);
}

}  // namespace ltldmp::experiments::figures
