#include "learn/nn/mlp_io.h"

#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "base/atomic_file.h"
#include "base/format_number.h"
#include "base/input_error.h"
#include "base/parse_number.h"
#include "base/quote.h"

namespace ltldmp::learn::nn {
namespace {

constexpr std::string_view kMagic = "ltldmp-mlp";
constexpr int kVersion = 1;
constexpr int kSignificantDigits = 17;  // enough for every double to round-trip exactly

// Appends `value` with 17 significant digits, independent of the locale.
void AppendNumber(double value, std::string* out) {
  *out += base::FormatSignificant(value, kSignificantDigits);
}

using base::Quote;

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

bool ParseInt(std::string_view token, int* value) {
  std::int64_t parsed = 0;
  if (!base::ParseInteger(token, INT_MIN, INT_MAX, &parsed).empty()) return false;
  *value = static_cast<int>(parsed);
  return true;
}

// Reads the text line by line, keeping the 1-based number of the last line read; every
// error it throws names the source and that line.
class Reader {
 public:
  Reader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  int line_number() const { return line_number_; }

  [[noreturn]] void Fail(const std::string& reason) const {
    throw MlpFileError(source_, line_number_, reason);
  }

  // The next line's tokens; `what` says what was expected there if the text has ended.
  std::vector<std::string_view> NextTokens(const std::string& what) {
    std::string_view line;
    if (!NextLine(&line)) {
      ++line_number_;
      Fail("unexpected end of file, expected " + what);
    }
    return Split(line);
  }

  // Throws unless only blank lines remain.
  void ExpectEnd() {
    std::string_view line;
    while (NextLine(&line)) {
      if (!Split(line).empty()) Fail("expected nothing after 'end', got " + Quote(line));
    }
  }

  std::string_view last_line() const { return last_line_; }

 private:
  bool NextLine(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    *line = text_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    pos_ = end + 1;
    ++line_number_;
    last_line_ = *line;
    return true;
  }

  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_number_ = 0;
  std::string_view last_line_;
};

// Expects the line "<keyword> <width>" and returns the width (>= 1).
int ReadWidth(Reader* reader, const std::string& keyword) {
  const std::string expected = "'" + keyword + " <width>'";
  const std::vector<std::string_view> tokens = reader->NextTokens(expected);
  int value = 0;
  if (tokens.size() != 2 || tokens[0] != keyword || !ParseInt(tokens[1], &value)) {
    reader->Fail("expected " + expected + ", got " + Quote(reader->last_line()));
  }
  if (value < 1) {
    reader->Fail("expected a width >= 1 after '" + keyword + "', got " + Quote(tokens[1]));
  }
  return value;
}

// Expects the line "layer <l> <part> <dims...>".
void ReadLayerHeader(Reader* reader, int layer, const std::string& part,
                     const std::vector<int>& dims) {
  std::string expected = "layer " + std::to_string(layer) + " " + part;
  for (int d : dims) expected += " " + std::to_string(d);
  const std::vector<std::string_view> tokens = reader->NextTokens(Quote(expected));
  bool ok = tokens.size() == 3 + dims.size() && tokens[0] == "layer" && tokens[2] == part;
  int value = 0;
  ok = ok && ParseInt(tokens[1], &value) && value == layer;
  for (size_t i = 0; ok && i < dims.size(); ++i) {
    ok = ParseInt(tokens[3 + i], &value) && value == dims[i];
  }
  if (!ok) reader->Fail("expected " + Quote(expected) + ", got " + Quote(reader->last_line()));
}

// Reads one line of exactly `count` finite numbers into out[0], out[stride], ...
void ReadNumbers(Reader* reader, int count, const std::string& what, double* out,
                 Eigen::Index stride) {
  const std::vector<std::string_view> tokens =
      reader->NextTokens(what + " (" + std::to_string(count) + " numbers)");
  if (static_cast<int>(tokens.size()) != count) {
    reader->Fail("expected " + std::to_string(count) + " numbers in " + what + ", got " +
                 std::to_string(tokens.size()));
  }
  for (int i = 0; i < count; ++i) {
    double value = 0;
    const std::string problem = base::ParseFiniteNumber(tokens[i], &value);
    if (!problem.empty())
      reader->Fail("entry " + std::to_string(i) + " of " + what + ": " + problem);
    out[i * stride] = value;
  }
}

std::string SystemReason(int error) { return std::strerror(error); }

}  // namespace

MlpFileError::MlpFileError(const std::string& path, int line, const std::string& reason)
    : base::InputError(path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                       reason),
      path_(path),
      line_(line),
      reason_(reason) {}

std::string MlpToText(const Mlp& mlp) {
  const MlpShape& shape = mlp.shape();
  std::string text;
  text.reserve(static_cast<size_t>(mlp.ParameterCount()) * 25 + 256);
  text += std::string(kMagic) + " " + std::to_string(kVersion) + "\n";
  text += "inputs " + std::to_string(shape.inputs) + "\n";
  text += "hidden " + std::to_string(shape.hidden.size());
  for (int width : shape.hidden) text += " " + std::to_string(width);
  text += "\noutputs " + std::to_string(shape.outputs) + "\n";
  for (int l = 0; l < mlp.num_layers(); ++l) {
    const Eigen::Map<const Eigen::MatrixXd> weight = mlp.weight(l);
    const Eigen::Map<const Eigen::VectorXd> bias = mlp.bias(l);
    text += "layer " + std::to_string(l) + " weight " + std::to_string(weight.rows()) + " " +
            std::to_string(weight.cols()) + "\n";
    for (Eigen::Index i = 0; i < weight.rows(); ++i) {
      for (Eigen::Index j = 0; j < weight.cols(); ++j) {
        if (j > 0) text += ' ';
        AppendNumber(weight(i, j), &text);
      }
      text += '\n';
    }
    text += "layer " + std::to_string(l) + " bias " + std::to_string(bias.size()) + "\n";
    for (Eigen::Index i = 0; i < bias.size(); ++i) {
      if (i > 0) text += ' ';
      AppendNumber(bias[i], &text);
    }
    text += '\n';
  }
  text += "end\n";
  return text;
}

Mlp MlpFromText(std::string_view text, const std::string& source_name) {
  Reader reader(text, source_name);
  const std::string magic = std::string(kMagic) + " " + std::to_string(kVersion);
  {
    const std::vector<std::string_view> tokens =
        reader.NextTokens("the magic line " + Quote(magic));
    int version = 0;
    if (tokens.size() == 2 && tokens[0] == kMagic && ParseInt(tokens[1], &version) &&
        version != kVersion) {
      reader.Fail("unsupported format version " + std::to_string(version) + ", expected " +
                  std::to_string(kVersion));
    }
    if (tokens.size() != 2 || tokens[0] != kMagic || version != kVersion) {
      reader.Fail("expected the magic line " + Quote(magic) + " (an ltldmp network file), got " +
                  Quote(reader.last_line()));
    }
  }

  MlpShape shape;
  shape.inputs = ReadWidth(&reader, "inputs");
  {
    const std::string expected = "'hidden <count> <width>...'";
    const std::vector<std::string_view> tokens = reader.NextTokens(expected);
    int count = -1;
    if (tokens.size() < 2 || tokens[0] != "hidden" || !ParseInt(tokens[1], &count) || count < 0) {
      reader.Fail("expected " + expected + ", got " + Quote(reader.last_line()));
    }
    if (static_cast<size_t>(count) != tokens.size() - 2) {
      reader.Fail("expected " + std::to_string(count) + " hidden widths after the count, got " +
                  std::to_string(tokens.size() - 2));
    }
    shape.hidden.assign(count, 0);
    for (int i = 0; i < count; ++i) {
      if (!ParseInt(tokens[2 + i], &shape.hidden[i]) || shape.hidden[i] < 1) {
        reader.Fail("expected an integer >= 1 as hidden width " + std::to_string(i) + ", got " +
                    Quote(tokens[2 + i]));
      }
    }
  }
  shape.outputs = ReadWidth(&reader, "outputs");
  try {  // what remains to check is the total size
    shape.Validate();
  } catch (const base::InputError& error) {
    reader.Fail(std::string("bad network shape: ") + error.what());
  }

  Eigen::VectorXd parameters(shape.ParameterCount());
  const std::vector<internal::LayerSlice> slices = internal::MakeLayerSlices(shape);
  for (int l = 0; l < shape.num_layers(); ++l) {
    const internal::LayerSlice& s = slices[l];
    const std::string name = "layer " + std::to_string(l);
    ReadLayerHeader(&reader, l, "weight", {s.outputs, s.inputs});
    for (int i = 0; i < s.outputs; ++i) {
      // Row i of the column-major W: entries i, i + out, i + 2 out, ...
      ReadNumbers(&reader, s.inputs,
                  "row " + std::to_string(i) + " of " + name + " weight (" +
                      std::to_string(s.outputs) + " x " + std::to_string(s.inputs) + ")",
                  parameters.data() + s.weight_offset + i, s.outputs);
    }
    ReadLayerHeader(&reader, l, "bias", {s.outputs});
    ReadNumbers(&reader, s.outputs, name + " bias", parameters.data() + s.bias_offset, 1);
  }
  {
    const std::vector<std::string_view> tokens = reader.NextTokens("'end'");
    if (tokens.size() != 1 || tokens[0] != "end") {
      reader.Fail("expected 'end', got " + Quote(reader.last_line()));
    }
  }
  reader.ExpectEnd();
  return Mlp(shape, parameters);
}

void SaveMlp(const Mlp& mlp, const std::filesystem::path& path) {
  const std::string text = MlpToText(mlp);
  try {
    base::WriteFileAtomically(path, text);
  } catch (const std::filesystem::filesystem_error& error) {
    std::string reason = "cannot write the network file: " + error.code().message();
    if (!error.path1().empty() && error.path1() != path)
      reason += " (" + error.path1().string() + ")";
    throw MlpFileError(path.string(), 0, reason);
  }
}

Mlp LoadMlp(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    throw MlpFileError(name, 0, "expected a network file, got a folder");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw MlpFileError(name, 0, "cannot open for reading: " + SystemReason(errno));
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw MlpFileError(name, 0, "cannot read: " + SystemReason(errno));
  return MlpFromText(contents.str(), name);
}

}  // namespace ltldmp::learn::nn
