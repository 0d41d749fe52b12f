#include "experiments/figures/figures_config.h"

#include <sstream>
#include <utility>

#include "base/parse_number.h"
#include "experiments/runner/yaml_input.h"

namespace ltldmp::experiments::figures {
namespace {

using runner::FieldAt;
using runner::YamlEntry;
using runner::YamlMap;
using runner::YamlValue;

constexpr runner::Named<FigureType> kFigureTypes[] = {
    {"one_shot", FigureType::kOneShot},       {"elaboration", FigureType::kElaboration},
    {"loss_curve", FigureType::kLossCurve},   {"pose_dimensions", FigureType::kPoseDimensions},
    {"spill_chart", FigureType::kSpillChart},
};

// The formats the figure writers know; the values are unused, the table is the list of names.
constexpr runner::Named<int> kFormats[] = {{"png", 0}, {"svg", 0}, {"pdf", 0}};

// The seed of the run a figure draws. Seeds of the committed experiments are below 20; a seed
// beyond this is a typo (the experiments' own seeds have the same bound).
constexpr std::int64_t kMaxSeed = 1000000000;

const std::vector<std::string> kFigureKeys = {"name",         "type", "experiment", "seed",
                                              "learned_mode", "task", "metric",     "modes",
                                              "draw",         "title"};

FigureEntry ParseEntry(const YamlValue& value, const std::filesystem::path& folder) {
  const YamlMap map(value, "a map with name, type and experiment");
  map.AllowOnly(kFigureKeys);
  FigureEntry entry;
  entry.where = value.place.at.ToString();
  for (const YamlEntry& item : map.entries()) {
    const YamlValue& v = item.value;
    if (item.key == "name") {
      entry.name = runner::ReadScalar(v, "a name");
    } else if (item.key == "type") {
      entry.type = runner::ReadEnum(v, kFigureTypes);
    } else if (item.key == "experiment") {
      entry.experiment = folder / runner::ReadScalar(v, "a path to an experiment file");
    } else if (item.key == "seed") {
      entry.seed = static_cast<int>(runner::ReadInteger(v, runner::IntegerRange{0, kMaxSeed}));
    } else if (item.key == "learned_mode") {
      entry.learned_mode = runner::ReadScalar(v, "a mode");
    } else if (item.key == "task") {
      entry.task = runner::ReadScalar(v, "a task");
    } else if (item.key == "metric") {
      entry.metric = runner::ReadScalar(v, "a column of the runs' epoch logs");
    } else if (item.key == "modes") {
      entry.modes = runner::ReadTexts(v, 1);
    } else if (item.key == "draw") {
      const std::vector<YamlValue> items = runner::ListItems(v, "a non-empty list", 1);
      for (const YamlValue& draw : items) {
        const std::string text = runner::ReadScalar(draw, "a text");
        if (!ParseDrawItem(text)) {
          draw.place.Reject("avoid:<object>:<radius>, patrol:<object> or steady:<low>:<high>",
                            runner::Quote(text));
        }
        entry.draw.push_back(text);
      }
    } else {
      entry.title = runner::ReadScalar(v, "a text");
    }
  }
  auto require = [&](const char* key) {
    if (map.Find(key) == nullptr) {
      value.place.Reject(std::string("a '") + key + "' key", "none");
    }
  };
  require("name");
  require("type");
  require("experiment");
  if (entry.type == FigureType::kLossCurve || entry.type == FigureType::kPoseDimensions) {
    require("task");
  }
  if (entry.type == FigureType::kLossCurve || entry.type == FigureType::kSpillChart) {
    require("modes");
  }
  return entry;
}

}  // namespace

std::optional<DrawItem> ParseDrawItem(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ':');) parts.push_back(part);
  auto number = [](const std::string& field, double* value) {
    return base::ParseFiniteNumber(field, value).empty();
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
  const YamlValue document = runner::LoadYamlDocument(text, file.string(), "figures file");
  const YamlMap top(document, "a map with name, formats, figures");
  top.AllowOnly({"name", "formats", "figures"});
  FiguresConfig config;
  if (const YamlEntry* name = top.Find("name")) {
    config.name = runner::ReadScalar(name->value, "a name");
  }
  if (const YamlEntry* formats = top.Find("formats")) {
    config.formats.clear();
    for (const YamlValue& item : runner::ListItems(formats->value, "a non-empty list", 1)) {
      runner::ReadEnum(item, kFormats);
      config.formats.push_back(item.node.Scalar());
    }
  }
  const YamlEntry* figures = top.Find("figures");
  if (figures == nullptr) document.place.Reject("a 'figures' key", "none");
  std::vector<std::pair<std::string, runner::SourceLocation>> names;
  for (const YamlValue& node : runner::ListItems(figures->value, "a non-empty list", 1)) {
    FigureEntry entry = ParseEntry(node, file.parent_path());
    for (const auto& [name, first] : names) {
      if (name == entry.name) {
        FieldAt{node.place.at, node.place.field + ".name", ""}.Reject(
            "unique names",
            runner::Quote(entry.name) + " again (first at " + runner::LineAndColumn(first) + ")");
      }
    }
    names.emplace_back(entry.name, node.place.at);
    config.figures.push_back(std::move(entry));
  }
  if (config.name.empty()) config.name = file.stem().string();
  return config;
}

FiguresConfig LoadFiguresConfig(const std::filesystem::path& file) {
  return ParseFiguresConfig(runner::ReadYamlFile(file.string(), "figures file"), file);
}

}  // namespace ltldmp::experiments::figures
