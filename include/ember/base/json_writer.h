#pragma once

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

namespace ember
{
  /**
   * A small JSON value: enough for summary.json (objects keep insertion
   * order so the file reads top to bottom like the run did).
   */
  class JsonValue
  {
  public:
    JsonValue();
    JsonValue(double value);
    JsonValue(int value);
    JsonValue(unsigned int value);
    JsonValue(unsigned long value);
    JsonValue(unsigned long long value);
    JsonValue(long value);
    JsonValue(bool value);
    JsonValue(const char *value);
    JsonValue(const std::string &value);
    JsonValue(const std::vector<double> &values);
    JsonValue(const std::vector<std::string> &values);

    static JsonValue
    object();
    static JsonValue
    array();

    /** Object member access; creates the member (turning null into an object). */
    JsonValue &
    operator[](const std::string &key);

    /** Append to an array (turning null into an array). */
    void
    push_back(const JsonValue &value);

    bool
    has(const std::string &key) const;

    /** The member @p key of an object, or nullptr. */
    const JsonValue *
    find(const std::string &key) const;

    /** The value of a number (double or integer); NaN for anything else (null included). */
    double
    as_number() const;

    void
    write(std::ostream &out, unsigned int indent = 0) const;

  private:
    enum class Kind
    {
      null,
      number,
      integer,
      boolean,
      string,
      array,
      object
    };
    Kind                                                 kind;
    double                                               number;
    long long                                            integer;
    bool                                                 boolean;
    std::string                                          text;
    std::vector<JsonValue>                               elements;
    std::vector<std::pair<std::string, JsonValue>>       members;
  };

  /** Write @p value to @p filename atomically (temporary file, then rename). */
  void
  write_json_file(const std::string &filename, const JsonValue &value);
} // namespace ember
