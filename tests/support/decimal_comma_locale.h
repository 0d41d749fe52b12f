#pragma once
// A decimal-comma locale (de_DE.UTF-8) for the length of a scope, as a host program sets one (a
// Python session after locale.setlocale(locale.LC_ALL, "de_DE.UTF-8")): the C locale (printf,
// strtod) and the global C++ locale (streams made from then on) both switch, and both are put
// back when the object goes. Machines without the locale skip the test:
//
//   const test::DecimalCommaLocale comma;
//   if (!comma.active()) GTEST_SKIP() << comma.why_not();
//
// `localedef -i de_DE -f UTF-8 de_DE.UTF-8` (Debian package `locales`) generates the locale.

#include <clocale>
#include <locale>
#include <stdexcept>
#include <string>

namespace ltldmp::test {

class DecimalCommaLocale {
 public:
  static constexpr const char* kName = "de_DE.UTF-8";

  DecimalCommaLocale() : saved_cpp_(std::locale()) {
    const char* c = std::setlocale(LC_ALL, nullptr);
    saved_c_ = c != nullptr ? c : "C";
    try {
      const std::locale comma(kName);
      std::locale::global(comma);
    } catch (const std::runtime_error&) {
      return;  // not installed: nothing switched
    }
    active_ = std::setlocale(LC_ALL, kName) != nullptr;
  }
  ~DecimalCommaLocale() {
    std::locale::global(saved_cpp_);
    std::setlocale(LC_ALL, saved_c_.c_str());
  }
  DecimalCommaLocale(const DecimalCommaLocale&) = delete;
  DecimalCommaLocale& operator=(const DecimalCommaLocale&) = delete;

  /// Whether both locales are de_DE.UTF-8 now.
  bool active() const { return active_; }
  /// Why not, for GTEST_SKIP.
  std::string why_not() const {
    return std::string("no ") + kName +
           " locale on this machine (localedef -i de_DE -f UTF-8 de_DE.UTF-8 generates it)";
  }

 private:
  std::locale saved_cpp_;
  std::string saved_c_;
  bool active_ = false;
};

}  // namespace ltldmp::test
