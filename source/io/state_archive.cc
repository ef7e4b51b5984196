#include <ember/base/input_error.h>
#include <ember/io/state_archive.h>

#include <cstdint>

namespace ember
{
  namespace
  {
    const std::string magic = "EMBER-STATE 1\n";

    void
    append_size(std::string &out, const std::uint64_t n)
    {
      out.append(reinterpret_cast<const char *>(&n), sizeof(n));
    }

    /** Reads the archive's bytes front to back; a read past the end is a truncated file. */
    class Cursor
    {
    public:
      /** Read @p bytes from @p start on. */
      Cursor(const std::string &bytes, const std::size_t start, const std::string &origin)
        : bytes(bytes)
        , origin(origin)
        , position(start)
      {}

      std::uint64_t
      size()
      {
        std::uint64_t n;
        std::memcpy(&n, take(sizeof(n)), sizeof(n));
        return n;
      }

      std::string
      text(const std::uint64_t n)
      {
        const char *start = take(n);
        return std::string(start, n);
      }

      bool
      at_end() const
      {
        return position == bytes.size();
      }

    private:
      const std::string &bytes;
      const std::string &origin;
      std::size_t        position;

      const char *
      take(const std::uint64_t n)
      {
        require_input(n <= bytes.size() - position,
                      "checkpoint file '" + origin + "' is truncated or corrupted (it ends inside an entry)");
        const char *start = bytes.data() + position;
        position += n;
        return start;
      }
    };
  } // namespace

  unsigned long
  checksum(const std::string &bytes)
  {
    std::uint64_t hash = 14695981039346656037ull;
    for (const unsigned char c : bytes)
      {
        hash ^= c;
        hash *= 1099511628211ull;
      }
    return hash;
  }

  StateArchive::StateArchive(const std::string &bytes, const std::string &origin)
    : origin(origin)
  {
    require_input(bytes.compare(0, magic.size(), magic) == 0,
                  "'" + origin + "' is not an Ember checkpoint file (it does not start with its mark)");
    Cursor              cursor(bytes, magic.size(), origin);
    const std::uint64_t n = cursor.size();
    for (std::uint64_t i = 0; i < n; ++i)
      {
        const std::string key = cursor.text(cursor.size());
        entries[key]          = cursor.text(cursor.size());
      }
    require_input(cursor.at_end(), "checkpoint file '" + origin + "' has bytes after its last entry");
  }

  std::string
  StateArchive::bytes() const
  {
    std::string out = magic;
    append_size(out, entries.size());
    for (const auto &[key, stored] : entries)
      {
        append_size(out, key.size());
        out += key;
        append_size(out, stored.size());
        out += stored;
      }
    return out;
  }

  void
  StateArchive::put_raw(const std::string &key, const Kind kind, const void *data, const std::size_t n_bytes)
  {
    std::string stored(1, static_cast<char>(kind));
    stored.append(static_cast<const char *>(data), n_bytes);
    entries[key] = std::move(stored);
  }

  const std::string &
  StateArchive::raw(const std::string &key, const Kind kind) const
  {
    const auto entry = entries.find(key);
    require_input(entry != entries.end(),
                  "checkpoint file '" + origin + "' holds no '" + key +
                    "' (written by a run of another scene, or with other physics enabled?)");
    require_input(!entry->second.empty() && entry->second[0] == kind,
                  "checkpoint file '" + origin + "': '" + key + "' is of another kind than this run reads");
    return entry->second;
  }

  void
  StateArchive::check_size(const std::string &key,
                           const std::string &stored,
                           const std::size_t  item_size,
                           const std::size_t  expected) const
  {
    const std::size_t n = (stored.size() - 1) / item_size;
    require_input((stored.size() - 1) % item_size == 0 && n == expected,
                  "checkpoint file '" + origin + "': '" + key + "' holds " + std::to_string(n) +
                    " values where this run has " + std::to_string(expected) +
                    " (written with another mesh, basis or rank count?)");
  }

  bool
  StateArchive::has(const std::string &key) const
  {
    return entries.count(key) > 0;
  }

  void
  StateArchive::put_value(const std::string &key, const double value)
  {
    put_raw(key, value_kind, &value, sizeof(value));
  }

  void
  StateArchive::put_count(const std::string &key, const unsigned long value)
  {
    const std::uint64_t v = value;
    put_raw(key, count_kind, &v, sizeof(v));
  }

  void
  StateArchive::put_values(const std::string &key, const std::vector<double> &values)
  {
    put_raw(key, value_kind, values.data(), values.size() * sizeof(double));
  }

  void
  StateArchive::put_values(const std::string &key, const dealii::Vector<double> &values)
  {
    put_raw(key, value_kind, values.data(), values.size() * sizeof(double));
  }

  void
  StateArchive::put_owned(const std::string &key, const dealii::PETScWrappers::MPI::Vector &vector)
  {
    const auto [first, last] = vector.local_range();
    std::vector<double> owned(last - first);
    for (auto i = first; i < last; ++i)
      owned[i - first] = vector(i);
    put_values(key, owned);
  }

  void
  StateArchive::put_texts(const std::string &key, const std::vector<std::string> &texts)
  {
    std::string stored;
    append_size(stored, texts.size());
    for (const auto &text : texts)
      {
        append_size(stored, text.size());
        stored += text;
      }
    put_raw(key, texts_kind, stored.data(), stored.size());
  }

  double
  StateArchive::get_value(const std::string &key) const
  {
    const std::string &stored = raw(key, value_kind);
    check_size(key, stored, sizeof(double), 1);
    double value;
    std::memcpy(&value, stored.data() + 1, sizeof(value));
    return value;
  }

  unsigned long
  StateArchive::get_count(const std::string &key) const
  {
    const std::string &stored = raw(key, count_kind);
    check_size(key, stored, sizeof(std::uint64_t), 1);
    std::uint64_t value;
    std::memcpy(&value, stored.data() + 1, sizeof(value));
    return value;
  }

  void
  StateArchive::get_values(const std::string &key, std::vector<double> &values) const
  {
    const std::string &stored = raw(key, value_kind);
    check_size(key, stored, sizeof(double), values.size());
    if (!values.empty())
      std::memcpy(values.data(), stored.data() + 1, values.size() * sizeof(double));
  }

  void
  StateArchive::get_values(const std::string &key, dealii::Vector<double> &values) const
  {
    const std::string &stored = raw(key, value_kind);
    check_size(key, stored, sizeof(double), values.size());
    if (values.size() > 0)
      std::memcpy(values.data(), stored.data() + 1, values.size() * sizeof(double));
  }

  std::vector<double>
  StateArchive::get_any_values(const std::string &key) const
  {
    const std::string &stored = raw(key, value_kind);
    std::vector<double> values((stored.size() - 1) / sizeof(double));
    get_values(key, values);
    return values;
  }

  void
  StateArchive::get_owned(const std::string &key, dealii::PETScWrappers::MPI::Vector &vector) const
  {
    const auto [first, last] = vector.local_range();
    std::vector<double> owned(last - first);
    get_values(key, owned);
    for (auto i = first; i < last; ++i)
      vector(i) = owned[i - first];
    vector.compress(dealii::VectorOperation::insert);
  }

  std::vector<std::string>
  StateArchive::get_texts(const std::string &key) const
  {
    const std::string &stored = raw(key, texts_kind);
    Cursor             cursor(stored, 1, origin);
    std::vector<std::string> texts(cursor.size());
    for (auto &text : texts)
      text = cursor.text(cursor.size());
    require_input(cursor.at_end(), "checkpoint file '" + origin + "': '" + key + "' is corrupted");
    return texts;
  }
} // namespace ember
