#include "robomimic/dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include "base/atomic_file.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "base/parse_number.h"
#include "base/quote.h"
#include "robomimic/hdf5_io.h"

namespace ltldmp::robomimic {
namespace {

using internal::DatasetInfo;
using internal::Handle;
using internal::Reader;
using internal::Session;
using internal::Writer;

std::string ShapeText(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    text += (i ? ", " : "") + std::to_string(shape[i]);
  }
  return text + (shape.size() == 1 ? ",)" : ")");
}

// --- validation ------------------------------------------------------------------------------

bool IsPlainName(const std::string& key) {
  if (key.empty()) return false;
  return std::all_of(key.begin(), key.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '.' || c == '-';
  });
}

template <typename T>
void RequireConsistent(const Array<T>& array, const std::string& where) {
  std::size_t count = 1;
  for (std::size_t n : array.shape) count *= n;
  if (array.shape.empty() || count != array.values.size()) {
    throw base::InputError(where + ": shape " + ShapeText(array.shape) + " needs " +
                           std::to_string(count) + " values, got " +
                           std::to_string(array.values.size()));
  }
}

void RequireFinite(const std::vector<double>& values, const std::string& where) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw base::InputError(where + ": expected finite numbers, got " +
                             (std::isnan(values[i]) ? "NaN" : "Inf") + " at flat index " +
                             std::to_string(i));
    }
  }
}

void ValidateObservations(const Demo& demo, const std::map<std::string, FloatArray>& obs,
                          const std::map<std::string, ByteArray>& images,
                          const std::string& where) {
  for (const auto& [key, array] : obs) {
    const std::string at = where + "/" + key;
    if (!IsPlainName(key)) {
      throw base::InputError(at + ": expected a key of letters, digits, '_', '.' and '-'");
    }
    if (images.count(key) != 0) {
      throw base::InputError(at + ": both numbers and an image under the same key");
    }
    RequireConsistent(array, at);
    if (array.rows() != demo.samples()) {
      throw base::InputError(at + ": expected " + std::to_string(demo.samples()) +
                             " rows (one per action), got shape " + ShapeText(array.shape));
    }
    RequireFinite(array.values, at);
  }
  for (const auto& [key, array] : images) {
    const std::string at = where + "/" + key;
    if (!IsPlainName(key)) {
      throw base::InputError(at + ": expected a key of letters, digits, '_', '.' and '-'");
    }
    RequireConsistent(array, at);
    if (array.shape.size() != 4 || array.shape[3] != 3 || array.rows() != demo.samples()) {
      throw base::InputError(at + ": expected an image stack of shape (" +
                             std::to_string(demo.samples()) + ", H, W, 3), got " +
                             ShapeText(array.shape));
    }
  }
}

void ValidateDemo(const Demo& demo, const std::string& name) {
  const std::string& where = name;
  RequireConsistent(demo.actions, where + "/actions");
  if (demo.actions.shape.size() != 2 || demo.samples() < 1 || demo.actions.shape[1] < 1) {
    throw base::InputError(where + "/actions: expected shape (N, A) with N >= 1 and A >= 1, got " +
                           ShapeText(demo.actions.shape));
  }
  RequireFinite(demo.actions.values, where + "/actions");
  const std::size_t n = demo.samples();
  if (demo.rewards.size() != n) {
    throw base::InputError(where + "/rewards: expected " + std::to_string(n) +
                           " values (one per action), got " + std::to_string(demo.rewards.size()));
  }
  RequireFinite(demo.rewards, where + "/rewards");
  if (demo.dones.size() != n) {
    throw base::InputError(where + "/dones: expected " + std::to_string(n) +
                           " values (one per action), got " + std::to_string(demo.dones.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (demo.dones[i] != 0 && demo.dones[i] != 1) {
      throw base::InputError(where + "/dones: expected 0 or 1, got " +
                             std::to_string(demo.dones[i]) + " at index " + std::to_string(i));
    }
  }
  RequireConsistent(demo.states, where + "/states");
  if (demo.states.shape.size() != 2 || demo.states.rows() != n || demo.states.shape[1] < 1) {
    throw base::InputError(where + "/states: expected shape (" + std::to_string(n) +
                           ", S) with S >= 1, got " + ShapeText(demo.states.shape));
  }
  RequireFinite(demo.states.values, where + "/states");
  ValidateObservations(demo, demo.obs, demo.images, where + "/obs");
  if (!demo.next_obs.empty() || !demo.next_images.empty()) {
    ValidateObservations(demo, demo.next_obs, demo.next_images, where + "/next_obs");
    auto same_keys = [](const auto& a, const auto& b) {
      return a.size() == b.size() &&
             std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) {
               return x.first == y.first && x.second.shape == y.second.shape;
             });
    };
    if (!same_keys(demo.obs, demo.next_obs) || !same_keys(demo.images, demo.next_images)) {
      throw base::InputError(where +
                             "/next_obs: expected the same keys and shapes as obs, or no next_obs");
    }
  }
  for (const auto& [key, value] : demo.attributes) {
    (void)value;
    if (!IsPlainName(key) || key == "num_samples") {
      throw base::InputError(where + ": attribute " + base::Quote(key) +
                             ": expected a plain name other than num_samples");
    }
  }
}

// --- writing ---------------------------------------------------------------------------------

void WriteObservations(Writer& writer, hid_t demo_group, const std::string& group_name,
                       const std::map<std::string, FloatArray>& obs,
                       const std::map<std::string, ByteArray>& images, const std::string& where) {
  Handle group = writer.CreateGroup(demo_group, group_name, where + "/" + group_name);
  for (const auto& [key, array] : obs) {
    writer.WriteDoubles(group.get(), key, array.shape, array.values.data(),
                        where + "/" + group_name + "/" + key);
  }
  for (const auto& [key, array] : images) {
    writer.WriteBytes(group.get(), key, array.shape, array.values.data(),
                      where + "/" + group_name + "/" + key);
  }
}

void WriteDemo(Writer& writer, hid_t data, const Demo& demo, const std::string& name) {
  const std::string where = "data/" + name;
  Handle group = writer.CreateGroup(data, name, where);
  writer.WriteInt64Attribute(group.get(), "num_samples", static_cast<std::int64_t>(demo.samples()),
                             where);
  for (const auto& [key, value] : demo.attributes) {
    writer.WriteInt64Attribute(group.get(), key, value, where);
  }
  writer.WriteDoubles(group.get(), "actions", demo.actions.shape, demo.actions.values.data(),
                      where + "/actions");
  writer.WriteDoubles(group.get(), "rewards", {demo.rewards.size()}, demo.rewards.data(),
                      where + "/rewards");
  writer.WriteInt64s(group.get(), "dones", {demo.dones.size()}, demo.dones.data(),
                     where + "/dones");
  writer.WriteDoubles(group.get(), "states", demo.states.shape, demo.states.values.data(),
                      where + "/states");
  WriteObservations(writer, group.get(), "obs", demo.obs, demo.images, where);
  if (!demo.next_obs.empty() || !demo.next_images.empty()) {
    WriteObservations(writer, group.get(), "next_obs", demo.next_obs, demo.next_images, where);
  }
}

// --- reading ---------------------------------------------------------------------------------

// The index of a member named demo_<i> (i without leading zeros), or -1.
std::int64_t DemoIndex(const std::string& member) {
  const std::string prefix = "demo_";
  if (member.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = member.substr(prefix.size());
  if (digits.empty() || digits.size() > 9 || (digits.size() > 1 && digits[0] == '0')) return -1;
  std::int64_t index = -1;
  if (!base::ParseInteger(digits, 0, 999999999, &index).empty()) return -1;
  return index;
}

bool IsNumeric(DatasetInfo::Kind kind) {
  return kind == DatasetInfo::Kind::kFloat || kind == DatasetInfo::Kind::kInteger ||
         kind == DatasetInfo::Kind::kUnsigned8;
}

std::size_t Count(const std::vector<std::size_t>& shape) {
  std::size_t count = 1;
  for (std::size_t n : shape) count *= n;
  return count;
}

// A dataset of numbers converted to float64, of rank `rank` (0: any rank >= 1) and, when
// `rows` is not 0, that many rows.
FloatArray ReadNumbers(const Reader& reader, hid_t group, const std::string& name,
                       const std::string& where, std::size_t rank, std::size_t rows,
                       const std::string& expected) {
  Handle dataset = reader.OpenDataset(group, name, where);
  const DatasetInfo info = reader.Info(dataset.get(), where);
  if (!IsNumeric(info.kind)) {
    throw base::InputError(reader.path() + ": " + where + ": expected numbers, got " +
                           info.type_text);
  }
  if ((rank != 0 && info.shape.size() != rank) || info.shape.empty() ||
      (rows != 0 && info.shape[0] != rows)) {
    throw base::InputError(reader.path() + ": " + where + ": expected shape " + expected +
                           ", got " + ShapeText(info.shape));
  }
  FloatArray array;
  array.shape = info.shape;
  array.values = reader.ReadDoubles(dataset.get(), Count(info.shape), where);
  for (std::size_t i = 0; i < array.values.size(); ++i) {
    if (!std::isfinite(array.values[i])) {
      throw base::InputError(reader.path() + ": " + where + ": expected finite numbers, got " +
                             (std::isnan(array.values[i]) ? "NaN" : "Inf") + " at flat index " +
                             std::to_string(i));
    }
  }
  return array;
}

void ReadObservations(const Reader& reader, hid_t demo_group, const std::string& group_name,
                      std::size_t rows, const std::string& where,
                      std::map<std::string, FloatArray>* obs,
                      std::map<std::string, ByteArray>* images) {
  const std::string group_where = where + "/" + group_name;
  Handle group = reader.OpenGroup(demo_group, group_name, group_where);
  const std::string n = std::to_string(rows);
  for (const std::string& key : reader.Members(group.get(), group_where)) {
    const std::string at = group_where + "/" + key;
    Handle dataset = reader.OpenDataset(group.get(), key, at);
    const DatasetInfo info = reader.Info(dataset.get(), at);
    const bool image =
        info.kind == DatasetInfo::Kind::kUnsigned8 && info.shape.size() == 4 && info.shape[3] == 3;
    if (image) {
      if (info.shape[0] != rows) {
        throw base::InputError(reader.path() + ": " + at + ": expected shape (" + n +
                               ", H, W, 3) (one image per action), got " + ShapeText(info.shape));
      }
      ByteArray array;
      array.shape = info.shape;
      array.values = reader.ReadBytes(dataset.get(), Count(info.shape), at);
      (*images)[key] = std::move(array);
    } else {
      (*obs)[key] = ReadNumbers(reader, group.get(), key, at, 0, rows, "(" + n + ", ...)");
    }
  }
}

Demo ReadDemo(const Reader& reader, hid_t data, const std::string& name) {
  const std::string where = "data/" + name;
  Handle group = reader.OpenGroup(data, name, where);
  Demo demo;
  if (!reader.Has(group.get(), "actions")) {
    throw base::InputError(reader.path() + ": " + where +
                           "/actions: no such dataset (every demo needs its actions, N x A)");
  }
  demo.actions = ReadNumbers(reader, group.get(), "actions", where + "/actions", 2, 0, "(N, A)");
  const std::size_t n = demo.samples();
  const std::string rows = std::to_string(n);
  if (n < 1 || demo.actions.shape[1] < 1) {
    throw base::InputError(reader.path() + ": " + where +
                           "/actions: expected shape (N, A) with N >= 1 and A >= 1, got " +
                           ShapeText(demo.actions.shape));
  }
  if (const auto samples = reader.IntegerAttribute(group.get(), "num_samples", where)) {
    if (*samples != static_cast<std::int64_t>(n)) {
      throw base::InputError(reader.path() + ": " + where + ": attribute num_samples is " +
                             std::to_string(*samples) + " but actions has " + rows + " rows");
    }
  }
  for (const std::string& attribute : reader.AttributeNames(group.get(), where)) {
    if (attribute != "num_samples" && reader.IsIntegerAttribute(group.get(), attribute)) {
      demo.attributes[attribute] = *reader.IntegerAttribute(group.get(), attribute, where);
    }
  }
  if (reader.Has(group.get(), "rewards")) {
    demo.rewards =
        ReadNumbers(reader, group.get(), "rewards", where + "/rewards", 1, n, "(" + rows + ",)")
            .values;
  }
  if (reader.Has(group.get(), "dones")) {
    const std::string at = where + "/dones";
    Handle dataset = reader.OpenDataset(group.get(), "dones", at);
    const DatasetInfo info = reader.Info(dataset.get(), at);
    if (info.shape.size() != 1 || info.shape[0] != n) {
      throw base::InputError(reader.path() + ": " + at + ": expected shape (" + rows + ",), got " +
                             ShapeText(info.shape));
    }
    if (info.kind == DatasetInfo::Kind::kBoolean) {
      demo.dones = reader.ReadBooleans(dataset.get(), n, at);
    } else if (IsNumeric(info.kind)) {
      for (double value : ReadNumbers(reader, group.get(), "dones", at, 1, n, "").values) {
        if (value != 0 && value != 1) {
          throw base::InputError(reader.path() + ": " + at + ": expected 0 or 1, got " +
                                 base::FormatShortest(value));
        }
        demo.dones.push_back(static_cast<std::int64_t>(value));
      }
    } else {
      throw base::InputError(reader.path() + ": " + at + ": expected integers or booleans, got " +
                             info.type_text);
    }
  }
  if (reader.Has(group.get(), "states")) {
    demo.states =
        ReadNumbers(reader, group.get(), "states", where + "/states", 2, n, "(" + rows + ", S)");
  }
  if (reader.Has(group.get(), "obs")) {
    ReadObservations(reader, group.get(), "obs", n, where, &demo.obs, &demo.images);
  }
  if (reader.Has(group.get(), "next_obs")) {
    ReadObservations(reader, group.get(), "next_obs", n, where, &demo.next_obs, &demo.next_images);
  }
  return demo;
}

std::vector<std::string> ReadMask(const Reader& reader, hid_t mask, const std::string& split,
                                  const std::set<std::string>& demos) {
  const std::string where = "mask/" + split;
  if (!reader.Has(mask, split)) return {};
  Handle dataset = reader.OpenDataset(mask, split, where);
  std::vector<std::string> names = reader.ReadStrings(dataset.get(), where);
  for (const std::string& name : names) {
    if (demos.count(name) == 0) {
      throw base::InputError(reader.path() + ": " + where + ": names " + base::Quote(name) +
                             ", which is not a demo of data");
    }
  }
  return names;
}

}  // namespace

std::string DemoName(std::size_t index) { return "demo_" + std::to_string(index); }

void SplitTrainValid(double valid_fraction, Dataset* dataset) {
  if (!(valid_fraction >= 0 && valid_fraction < 1)) {
    throw base::InputError("valid_fraction: expected a number in [0, 1), got " +
                           base::FormatShortest(valid_fraction));
  }
  const std::size_t n = dataset->demos.size();
  std::size_t valid =
      static_cast<std::size_t>(std::llround(valid_fraction * static_cast<double>(n)));
  if (valid_fraction > 0 && n >= 2) valid = std::clamp<std::size_t>(valid, 1, n - 1);
  if (n < 2) valid = 0;
  dataset->train.clear();
  dataset->valid.clear();
  for (std::size_t i = 0; i < n; ++i) {
    (i < n - valid ? dataset->train : dataset->valid).push_back(DemoName(i));
  }
}

void ValidateDataset(const Dataset& dataset) {
  if (dataset.demos.empty()) throw base::InputError("dataset: expected at least one demo");
  for (std::size_t i = 0; i < dataset.demos.size(); ++i) {
    ValidateDemo(dataset.demos[i], DemoName(i));
  }
  std::set<std::string> seen;
  for (const auto* split : {&dataset.train, &dataset.valid}) {
    for (const std::string& name : *split) {
      bool known = false;
      for (std::size_t i = 0; i < dataset.demos.size() && !known; ++i) known = name == DemoName(i);
      if (!known) {
        throw base::InputError("mask: " + base::Quote(name) + " is not a demo of the dataset (" +
                               DemoName(0) + " to " + DemoName(dataset.demos.size() - 1) + ")");
      }
      if (!seen.insert(name).second) {
        throw base::InputError("mask: " + base::Quote(name) + " is listed twice");
      }
    }
  }
}

void WriteDataset(const std::filesystem::path& path, const Dataset& dataset, bool overwrite) {
  ValidateDataset(dataset);
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (std::filesystem::is_directory(status)) {
    throw base::InputError(path.string() + ": is a folder, expected a file name");
  }
  if (std::filesystem::exists(status) && !overwrite) {
    throw base::InputError(path.string() + ": exists; pass overwrite to replace it");
  }
  base::AtomicFile file(path);
  {
    Session session;
    Writer writer(file.temporary_path().string());
    Handle data = writer.CreateGroup(writer.file(), "data", "data");
    std::int64_t total = 0;
    for (const Demo& demo : dataset.demos) total += static_cast<std::int64_t>(demo.samples());
    writer.WriteInt64Attribute(data.get(), "total", total, "data");
    writer.WriteStringAttribute(data.get(), "env_args", dataset.env_args, "data");
    for (std::size_t i = 0; i < dataset.demos.size(); ++i) {
      WriteDemo(writer, data.get(), dataset.demos[i], DemoName(i));
    }
    data.Reset();
    if (!dataset.train.empty() || !dataset.valid.empty()) {
      Handle mask = writer.CreateGroup(writer.file(), "mask", "mask");
      writer.WriteStrings(mask.get(), "train", dataset.train, "mask/train");
      writer.WriteStrings(mask.get(), "valid", dataset.valid, "mask/valid");
    }
    writer.Close();
  }
  file.Commit();
}

Dataset ReadDataset(const std::filesystem::path& path) {
  Session session;
  const Reader reader(path.string());
  Dataset dataset;
  if (!reader.Has(reader.file(), "data")) {
    throw base::InputError(reader.path() +
                           ": no group data (robomimic's layout: data/demo_0/actions, ...)");
  }
  Handle data = reader.OpenGroup(reader.file(), "data", "data");
  dataset.env_args = reader.StringAttribute(data.get(), "env_args", "data").value_or("");
  std::vector<std::pair<std::int64_t, std::string>> members;
  for (const std::string& member : reader.Members(data.get(), "data")) {
    const std::int64_t index = DemoIndex(member);
    if (index >= 0 && reader.IsGroup(data.get(), member)) members.emplace_back(index, member);
  }
  if (members.empty()) {
    throw base::InputError(reader.path() +
                           ": data: no demo (groups data/demo_0, data/demo_1, ...)");
  }
  std::sort(members.begin(), members.end());
  std::set<std::string> names;
  std::int64_t total = 0;
  for (const auto& [index, member] : members) {
    dataset.demos.push_back(ReadDemo(reader, data.get(), member));
    dataset.demos.back().name = member;
    total += static_cast<std::int64_t>(dataset.demos.back().samples());
    names.insert(member);
  }
  if (const auto stated = reader.IntegerAttribute(data.get(), "total", "data")) {
    if (*stated != total) {
      throw base::InputError(reader.path() + ": data: attribute total is " +
                             std::to_string(*stated) + " but the demos have " +
                             std::to_string(total) + " samples");
    }
  }
  if (reader.Has(reader.file(), "mask")) {
    Handle mask = reader.OpenGroup(reader.file(), "mask", "mask");
    dataset.train = ReadMask(reader, mask.get(), "train", names);
    dataset.valid = ReadMask(reader, mask.get(), "valid", names);
  }
  return dataset;
}

}  // namespace ltldmp::robomimic
