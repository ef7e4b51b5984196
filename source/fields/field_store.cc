#include <ember/fields/field_store.h>

#include <algorithm>

namespace ember
{
  void
  FieldStore::Entry::add_reader(const std::string &reader) const
  {
    if (std::find(readers.begin(), readers.end(), reader) == readers.end())
      readers.push_back(reader);
  }

  const FieldStore::Entry *
  FieldStore::find_entry(const std::string &name) const
  {
    for (const Entry &e : entries)
      if (e.name == name)
        return &e;
    return nullptr;
  }

  bool
  FieldStore::has(const std::string &name) const
  {
    return find_entry(name) != nullptr;
  }

  std::vector<std::string>
  FieldStore::readers_of(const std::string &provider) const
  {
    std::vector<std::string> readers;
    for (const Entry &e : entries)
      if (e.provider == provider)
        for (const std::string &r : e.readers)
          if (std::find(readers.begin(), readers.end(), r) == readers.end())
            readers.push_back(r);
    return readers;
  }

  std::vector<std::string>
  FieldStore::description() const
  {
    std::vector<std::string> lines;
    for (const Entry &e : entries)
      {
        std::string line = e.name + " (from " + e.provider;
        if (!e.readers.empty())
          {
            line += "; read by ";
            for (std::size_t i = 0; i < e.readers.size(); ++i)
              line += (i > 0 ? ", " : "") + e.readers[i];
          }
        lines.push_back(line + ")");
      }
    return lines;
  }

  JsonValue
  FieldStore::to_json() const
  {
    JsonValue all = JsonValue::object();
    for (const Entry &e : entries)
      {
        JsonValue entry     = JsonValue::object();
        entry["provider"]   = e.provider;
        entry["readers"]    = e.readers;
        all[e.name]         = entry;
      }
    return all;
  }
} // namespace ember
