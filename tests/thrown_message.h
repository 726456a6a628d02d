// What a call throws, as one line: deal.II wraps its messages over lines,
// and the tests compare them as one.
#ifndef GYRE_TESTS_THROWN_MESSAGE_H
#define GYRE_TESTS_THROWN_MESSAGE_H

#include <cctype>
#include <exception>
#include <functional>
#include <string>

namespace gyre_test
{
  /// The message of what `f` throws, its white space runs folded to one
  /// blank ("" if it throws nothing).
  inline std::string
  thrown_message(const std::function<void()> &f)
  {
    try
      {
        f();
      }
    catch (const std::exception &e)
      {
        std::string one_line;
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            one_line += c;
          else if (!one_line.empty() && one_line.back() != ' ')
            one_line += ' ';
        return one_line;
      }
    return "";
  }
} // namespace gyre_test

#endif
