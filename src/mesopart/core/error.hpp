// Error: the one exception type of the library. It says what went wrong, where (file:line:key,
// or particle tag and step) and how to fix it. The CLI catches it and prints one clear message.
#pragma once
#include <stdexcept>
#include <string>

namespace mesopart {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what, const std::string& where = {},
                 const std::string& hint = {})
      : std::runtime_error(compose(what, where, hint)), what_(what), where_(where), hint_(hint) {}

  const std::string& message() const { return what_; }
  const std::string& where() const { return where_; }
  const std::string& hint() const { return hint_; }

 private:
  static std::string compose(const std::string& what, const std::string& where,
                             const std::string& hint) {
    std::string s = where.empty() ? what : where + ": " + what;
    if (!hint.empty()) s += "\n  hint: " + hint;
    return s;
  }
  std::string what_, where_, hint_;
};

}  // namespace mesopart
