#pragma once

#include <fstream>
#include <memory>
#include <streambuf>
#include <string>

namespace ember
{
  /**
   * While alive, everything written to std::cout and std::cerr also goes to a
   * file (a run's log.txt), as the screen showed it. Logs nest: a run inside
   * a study copies to its own file and to the study's.
   */
  class ScreenLog
  {
  public:
    /** Tee into @p filename, after what it holds if @p append (a resumed run's log goes on). */
    explicit ScreenLog(const std::string &filename, bool append = false);
    ~ScreenLog();
    ScreenLog(const ScreenLog &) = delete;
    ScreenLog &
    operator=(const ScreenLog &) = delete;

    /** Append @p text to the file alone (what the screen shows later, from elsewhere). */
    void
    write_to_file(const std::string &text);

  private:
    class Tee;
    std::ofstream        file;
    std::unique_ptr<Tee> out_tee;
    std::unique_ptr<Tee> err_tee;
    std::streambuf *     previous_out;
    std::streambuf *     previous_err;
  };
} // namespace ember
