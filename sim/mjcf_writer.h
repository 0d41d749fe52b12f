#pragma once
// The one way ltldmp writes MJCF text: elements with attributes, nested and rendered with a
// chosen indentation, attribute values escaped, numbers written locale-free with a stated
// number of significant digits. The PR-2 generator (robot/pr2_mjcf.h) and the scene generator
// (tasks/scene_mjcf.h) build their documents with it.
//
// Numbers: kExactDigits (17) significant digits by default, as printf's %.17g: enough that any
// double parses back to the same bits, so the compiled model holds exactly the numbers the
// generator computed. The scene generator asks for kSceneDigits (12) explicitly: its computed
// positions (cup walls, ball lattice, held poses) have always been rounded to 12 digits, and
// writing them exactly would change the compiled model and every result by a few ulps.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::sim {

/// Significant digits that make every double round-trip through its text.
inline constexpr int kExactDigits = 17;
/// Significant digits of the numbers the scene generator writes (see above).
inline constexpr int kSceneDigits = 12;

/// `value` with `digits` significant digits (1..17), exactly as printf("%.*g", digits, value)
/// in the C locale, whatever the process's locale (base::FormatSignificant). Throws
/// base::InputError for a digit count outside 1..17.
std::string MjcfNumber(double value, int digits = kExactDigits);

/// `text` as an attribute value between double quotes: & < > " and ' as XML entities.
std::string EscapeMjcfAttribute(std::string_view text);

/// One MJCF element: a tag, attributes in the order set, children (elements or verbatim text).
class MjcfElement {
 public:
  /// An element `<tag .../>` whose numbers get `digits` significant digits.
  explicit MjcfElement(std::string tag, int digits = kExactDigits);

  /// Sets an attribute (in call order; setting a name twice writes it twice, as MuJoCo then
  /// rejects). Text is escaped; numbers as MjcfNumber; lists space-separated; a quaternion as
  /// MuJoCo's w x y z.
  MjcfElement& Set(std::string_view name, std::string_view text);
  MjcfElement& Set(std::string_view name, const char* text);
  MjcfElement& Set(std::string_view name, double value);
  MjcfElement& Set(std::string_view name, int value);
  MjcfElement& Set(std::string_view name, std::initializer_list<double> values);
  MjcfElement& Set(std::string_view name, const Eigen::Vector3d& value);
  MjcfElement& Set(std::string_view name, const Eigen::Quaterniond& value);

  /// Appends a child element.
  MjcfElement& Add(MjcfElement child);
  /// Appends MJCF text written elsewhere, verbatim (no indentation, no line break added).
  MjcfElement& AddRaw(std::string mjcf);

  /// Number formatting of this element, for children built alike.
  int digits() const { return digits_; }

  /// The element as text, one line per element, children indented `indent_step` spaces more
  /// than their parent: `<tag a="1"/>` + "\n" without children, else `<tag a="1">` + "\n",
  /// the children, `</tag>` + "\n".
  std::string Text(int indent_step = 0) const;
  /// As Text, appended to `out`, this element indented `depth` * `indent_step` spaces.
  void AppendTo(std::string& out, int indent_step, int depth) const;

 private:
  std::string tag_;  // empty: verbatim text in raw_
  std::string raw_;
  int digits_;
  std::vector<std::pair<std::string, std::string>> attributes_;
  std::vector<MjcfElement> children_;
};

/// The text of a sequence of sibling elements (Text of each, in order).
std::string MjcfText(const std::vector<MjcfElement>& elements, int indent_step = 0);

}  // namespace ltldmp::sim
