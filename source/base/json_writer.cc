#include <ember/base/input_error.h>
#include <ember/base/json_writer.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace ember
{
  JsonValue::JsonValue()
    : kind(Kind::null)
    , number(0)
    , integer(0)
    , boolean(false)
  {}

  JsonValue::JsonValue(const double value)
    : JsonValue()
  {
    kind   = Kind::number;
    number = value;
  }

  JsonValue::JsonValue(const int value)
    : JsonValue()
  {
    kind    = Kind::integer;
    integer = value;
  }

  JsonValue::JsonValue(const unsigned int value)
    : JsonValue(static_cast<long>(value))
  {}

  JsonValue::JsonValue(const unsigned long value)
    : JsonValue(static_cast<long>(value))
  {}

  JsonValue::JsonValue(const unsigned long long value)
    : JsonValue(static_cast<long>(value))
  {}

  JsonValue::JsonValue(const long value)
    : JsonValue()
  {
    kind    = Kind::integer;
    integer = value;
  }

  JsonValue::JsonValue(const bool value)
    : JsonValue()
  {
    kind    = Kind::boolean;
    boolean = value;
  }

  JsonValue::JsonValue(const char *value)
    : JsonValue(std::string(value))
  {}

  JsonValue::JsonValue(const std::string &value)
    : JsonValue()
  {
    kind = Kind::string;
    text = value;
  }

  JsonValue::JsonValue(const std::vector<double> &values)
    : JsonValue()
  {
    kind = Kind::array;
    for (const double v : values)
      elements.emplace_back(v);
  }

  JsonValue::JsonValue(const std::vector<std::string> &values)
    : JsonValue()
  {
    kind = Kind::array;
    for (const auto &v : values)
      elements.emplace_back(v);
  }

  JsonValue
  JsonValue::object()
  {
    JsonValue v;
    v.kind = Kind::object;
    return v;
  }

  JsonValue
  JsonValue::array()
  {
    JsonValue v;
    v.kind = Kind::array;
    return v;
  }

  JsonValue &
  JsonValue::operator[](const std::string &key)
  {
    if (kind == Kind::null)
      kind = Kind::object;
    if (kind != Kind::object)
      throw std::logic_error("JsonValue: member access on a non-object");
    for (auto &member : members)
      if (member.first == key)
        return member.second;
    members.emplace_back(key, JsonValue());
    return members.back().second;
  }

  void
  JsonValue::push_back(const JsonValue &value)
  {
    if (kind == Kind::null)
      kind = Kind::array;
    if (kind != Kind::array)
      throw std::logic_error("JsonValue: push_back on a non-array");
    elements.push_back(value);
  }

  bool
  JsonValue::has(const std::string &key) const
  {
    for (const auto &member : members)
      if (member.first == key)
        return true;
    return false;
  }

  const JsonValue *
  JsonValue::find(const std::string &key) const
  {
    for (const auto &member : members)
      if (member.first == key)
        return &member.second;
    return nullptr;
  }

  double
  JsonValue::as_number() const
  {
    if (kind == Kind::number)
      return number;
    if (kind == Kind::integer)
      return static_cast<double>(integer);
    return std::numeric_limits<double>::quiet_NaN();
  }

  namespace
  {
    void
    write_string(std::ostream &out, const std::string &s)
    {
      out << '"';
      for (const char c : s)
        switch (c)
          {
            case '"':
              out << "\\\"";
              break;
            case '\\':
              out << "\\\\";
              break;
            case '\n':
              out << "\\n";
              break;
            case '\t':
              out << "\\t";
              break;
            default:
              if (static_cast<unsigned char>(c) < 0x20)
                {
                  char buffer[8];
                  std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
                  out << buffer;
                }
              else
                out << c;
          }
      out << '"';
    }
  } // namespace

  void
  JsonValue::write(std::ostream &out, const unsigned int indent) const
  {
    const std::string pad(indent + 2, ' ');
    switch (kind)
      {
        case Kind::null:
          out << "null";
          break;
        case Kind::number:
          // JSON has no NaN or infinity: write null so the file stays valid.
          if (std::isfinite(number))
            {
              std::ostringstream s;
              s << std::setprecision(15) << number;
              out << s.str();
            }
          else
            out << "null";
          break;
        case Kind::integer:
          out << integer;
          break;
        case Kind::boolean:
          out << (boolean ? "true" : "false");
          break;
        case Kind::string:
          write_string(out, text);
          break;
        case Kind::array:
          {
            bool scalar_only = true;
            for (const auto &e : elements)
              if (e.kind == Kind::array || e.kind == Kind::object)
                scalar_only = false;
            out << '[';
            for (std::size_t i = 0; i < elements.size(); ++i)
              {
                if (i > 0)
                  out << ',';
                if (scalar_only)
                  out << (i > 0 ? " " : "");
                else
                  out << '\n' << pad;
                elements[i].write(out, indent + 2);
              }
            if (!scalar_only && !elements.empty())
              out << '\n' << std::string(indent, ' ');
            out << ']';
            break;
          }
        case Kind::object:
          out << '{';
          for (std::size_t i = 0; i < members.size(); ++i)
            {
              out << (i > 0 ? ",\n" : "\n") << pad;
              write_string(out, members[i].first);
              out << ": ";
              members[i].second.write(out, indent + 2);
            }
          if (!members.empty())
            out << '\n' << std::string(indent, ' ');
          out << '}';
          break;
      }
  }

  void
  write_json_file(const std::string &filename, const JsonValue &value)
  {
    const std::string temporary = filename + ".tmp";
    {
      std::ofstream out(temporary);
      if (!out)
        throw RunError("cannot write '" + temporary + "'");
      value.write(out);
      out << '\n';
      if (!out)
        throw RunError("writing '" + temporary + "' failed");
    }
    if (std::rename(temporary.c_str(), filename.c_str()) != 0)
      throw RunError("cannot rename '" + temporary + "' to '" + filename + "'");
  }
} // namespace ember
