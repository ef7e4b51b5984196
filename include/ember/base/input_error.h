#pragma once

#include <stdexcept>
#include <string>

namespace ember
{
  /**
   * The user's input (scene file, --set override, mesh file, command line) is
   * at fault. The message names the file, line, parameter or value and says
   * what is allowed; main() prints it on one line and exits with status 2.
   */
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * The input was accepted but the run could not be carried out (a solver
   * diverged, a NaN appeared, an external tool failed). main() records it in
   * summary.json as status "failed" and exits with status 1.
   */
  class RunError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /** Throw InputError(message) unless @p condition holds. */
  inline void
  require_input(const bool condition, const std::string &message)
  {
    if (!condition)
      throw InputError(message);
  }
} // namespace ember
