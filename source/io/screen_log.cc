#include <ember/io/screen_log.h>

#include <iostream>

namespace ember
{
  /**
   * A stream buffer that hands every character to the screen's buffer and to
   * the file's. What the screen accepts decides success: a full disk must not
   * silence the run.
   */
  class ScreenLog::Tee : public std::streambuf
  {
  public:
    Tee(std::streambuf *screen, std::streambuf *file)
      : screen(screen)
      , file(file)
    {}

  protected:
    int
    overflow(const int c) override
    {
      if (traits_type::eq_int_type(c, traits_type::eof()))
        return traits_type::not_eof(c);
      file->sputc(traits_type::to_char_type(c));
      return screen->sputc(traits_type::to_char_type(c));
    }

    std::streamsize
    xsputn(const char *s, const std::streamsize n) override
    {
      file->sputn(s, n);
      return screen->sputn(s, n);
    }

    int
    sync() override
    {
      file->pubsync();
      return screen->pubsync();
    }

  private:
    std::streambuf *screen;
    std::streambuf *file;
  };

  ScreenLog::ScreenLog(const std::string &filename, const bool append)
    : file(filename, append ? std::ios::app : std::ios::out)
    , previous_out(std::cout.rdbuf())
    , previous_err(std::cerr.rdbuf())
  {
    out_tee = std::make_unique<Tee>(previous_out, file.rdbuf());
    err_tee = std::make_unique<Tee>(previous_err, file.rdbuf());
    std::cout.rdbuf(out_tee.get());
    std::cerr.rdbuf(err_tee.get());
  }

  ScreenLog::~ScreenLog()
  {
    std::cout.flush();
    std::cerr.flush();
    std::cout.rdbuf(previous_out);
    std::cerr.rdbuf(previous_err);
  }

  void
  ScreenLog::write_to_file(const std::string &text)
  {
    file << text << std::flush;
  }
} // namespace ember
