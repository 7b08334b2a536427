// scpi_text: the text handling every simulated instrument's parser shares: SCPI headers
// are matched in upper case, arguments trimmed, numbers answered in one fixed format.
#pragma once

#include <cctype>
#include <cstdio>
#include <string>

namespace pixelrig::cage::scpi_text {

inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// printf_format: "%.6f" for a supply's amperes and volts, "%.9e" for teslas.
inline std::string number(double v, const char* printf_format = "%.6f") {
  char b[40];
  std::snprintf(b, sizeof b, printf_format, v);
  return b;
}

}  // namespace pixelrig::cage::scpi_text
