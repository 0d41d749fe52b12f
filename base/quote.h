#pragma once
// How user-facing messages show text that came from the user: a value, a line of a file, a
// formula. Input can be anything (a binary file passed as a trace, a 10,000-character formula),
// and a message must stay one readable line that a terminal prints safely, so found text is
// always shown through these helpers.

#include <cstddef>
#include <string>
#include <string_view>

namespace ltldmp::base {

// `text` for display: printable ASCII and well-formed UTF-8 as they are, line breaks and tabs
// as \n, \r and \t, any other byte (control characters, DEL, bytes that are not UTF-8) as
// \xNN. No quotes added.
std::string Escape(std::string_view text);

// `text` in single quotes for the "got ..." part of a message, escaped as by Escape. Text
// longer than `max_shown` bytes is cut, and "..." inside the quotes marks the cut.
std::string Quote(std::string_view text, std::size_t max_shown = 60);

// A window of a long line around one position, for messages that point at a column with a
// caret: the escaped text of at most about `width` bytes around `position`, "..." where it was
// cut, and the column of `position` inside `text` (0-based, counted in bytes of the shown
// text), so a caret can be put under it.
struct Excerpt {
  std::string text;
  std::size_t caret = 0;
};
Excerpt ExcerptAround(std::string_view line, std::size_t position, std::size_t width = 72);

}  // namespace ltldmp::base
