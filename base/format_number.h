#pragma once
// Writing numbers for other programs (JSON, CSV, MJCF, ffmpeg's arguments, formula text), the
// same way everywhere and whatever the locale: printf and iostreams follow LC_NUMERIC and the
// global C++ locale, so a host that sets a decimal-comma locale (a Python session after
// locale.setlocale(locale.LC_ALL, "")) would otherwise make them write "0,5". These use
// std::to_chars, which ignores the locale. parse_number.h reads every finite result back to the
// same double.
//
// Non-finite values are written "nan", "inf" and "-inf" by every function here (a NaN's sign
// bit is dropped: it carries no meaning, and x86 sets it on 0/0). from_chars reads these, so
// ParseFiniteNumber rejects them with its "expected a finite number (no NaN or Inf)" message
// rather than "expected a number"; formats that cannot hold them (JSON) decide for themselves.
//
// Integers need no helper: std::to_string of an integer is locale-free (%d never groups).

#include <string>

namespace ltldmp::base {

/// Most significant digits FormatSignificant and decimals FormatFixed take.
inline constexpr int kMaxFormatDigits = 17;

/// The shortest text that reads back as exactly `value` (std::to_chars' shortest round trip:
/// "0.1", "1e+20", "5e-324", "-0", "123456"; fixed or scientific, whichever is shorter).
std::string FormatShortest(double value);

/// `value` with `digits` significant digits (1..kMaxFormatDigits), byte for byte what
/// printf("%.*g", digits, value) writes in the C locale for finite values. 17 digits read back
/// as the same double; fewer round. A digit count outside 1..17 is a programmer error (aborts).
std::string FormatSignificant(double value, int digits);

/// `value` with `decimals` digits after the point (0..kMaxFormatDigits), byte for byte what
/// printf("%.*f", decimals, value) writes in the C locale for finite values (ties round to
/// even, as glibc does). A decimal count outside 0..17 is a programmer error (aborts).
std::string FormatFixed(double value, int decimals);

}  // namespace ltldmp::base
