// The whitespace-separated fields of text formats (extxyz, LAMMPS data, DL_POLY CONFIG): one
// tokenizer and exact number parsers (the whole field must be the number; a leading '+' is
// allowed), shared so every reader accepts the same numbers.
#pragma once
#include <cctype>
#include <charconv>
#include <string_view>
#include <vector>

namespace mesopart {

inline bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

inline std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> tokens;
  std::size_t k = 0;
  while (k < s.size()) {
    while (k < s.size() && is_space(s[k])) ++k;
    const std::size_t start = k;
    while (k < s.size() && !is_space(s[k])) ++k;
    if (k > start) tokens.push_back(s.substr(start, k - start));
  }
  return tokens;
}

inline bool parse_double(std::string_view s, double& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

template <class Int>
bool parse_int(std::string_view s, Int& value) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  return ec == std::errc() && ptr == s.data() + s.size();
}

}  // namespace mesopart
