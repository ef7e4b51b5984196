#pragma once

#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <cstring>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace ember
{
  /**
   * One rank's share of a checkpoint: named entries of numbers and texts,
   * stored bit for bit, so a run resumed from it continues exactly where the
   * checkpointed run was. Each physics and coupling writes its own entries
   * under keys that start with its name ("mechanics/u0").
   *
   * Reading checks what it reads: an entry that is missing, of another kind,
   * or whose size differs from the container the run allocated (another
   * mesh, another basis) throws InputError naming the key and the file.
   */
  class StateArchive
  {
  public:
    /** An empty archive to write into. */
    StateArchive() = default;
    /** Parse what bytes() gave; @p origin names the file in messages. */
    StateArchive(const std::string &bytes, const std::string &origin);

    void
    put_value(const std::string &key, double value);
    void
    put_count(const std::string &key, unsigned long value);
    void
    put_values(const std::string &key, const std::vector<double> &values);
    void
    put_values(const std::string &key, const dealii::Vector<double> &values);
    /** The locally owned entries of @p vector, in the order of its owned range. */
    void
    put_owned(const std::string &key, const dealii::PETScWrappers::MPI::Vector &vector);
    void
    put_texts(const std::string &key, const std::vector<std::string> &texts);
    /** Plain records (structs of numbers), as their bytes. */
    template <typename T>
    void
    put_records(const std::string &key, const std::vector<T> &records);

    double
    get_value(const std::string &key) const;
    unsigned long
    get_count(const std::string &key) const;
    /** Into @p values, whose size must be the stored one. */
    void
    get_values(const std::string &key, std::vector<double> &values) const;
    void
    get_values(const std::string &key, dealii::Vector<double> &values) const;
    /** Any number of values (a list that grows with the run). */
    std::vector<double>
    get_any_values(const std::string &key) const;
    /** Into the owned entries of @p vector (the same owned range as when written). */
    void
    get_owned(const std::string &key, dealii::PETScWrappers::MPI::Vector &vector) const;
    std::vector<std::string>
    get_texts(const std::string &key) const;
    /** Into @p records, whose size must be the stored one. */
    template <typename T>
    void
    get_records(const std::string &key, std::vector<T> &records) const;

    bool
    has(const std::string &key) const;
    /** The archive as bytes (the rank's checkpoint file). */
    std::string
    bytes() const;

  private:
    /** Kind of entry: the first byte of its stored bytes. */
    enum Kind : char
    {
      value_kind  = 'd',
      count_kind  = 'u',
      texts_kind  = 's',
      record_kind = 'r'
    };
    std::map<std::string, std::string> entries;
    std::string                        origin;

    void
    put_raw(const std::string &key, Kind kind, const void *data, std::size_t n_bytes);
    /** The bytes of @p key, checked to be of @p kind. */
    const std::string &
    raw(const std::string &key, Kind kind) const;
    /** Fail unless @p key holds @p expected items of @p item_size bytes. */
    void
    check_size(const std::string &key, const std::string &stored, std::size_t item_size, std::size_t expected) const;
  };

  template <typename T>
  void
  StateArchive::put_records(const std::string &key, const std::vector<T> &records)
  {
    static_assert(std::is_trivially_copyable<T>::value, "records are stored as their bytes");
    put_raw(key, record_kind, records.data(), records.size() * sizeof(T));
  }

  template <typename T>
  void
  StateArchive::get_records(const std::string &key, std::vector<T> &records) const
  {
    static_assert(std::is_trivially_copyable<T>::value, "records are stored as their bytes");
    const std::string &stored = raw(key, record_kind);
    check_size(key, stored, sizeof(T), records.size());
    if (!records.empty())
      std::memcpy(static_cast<void *>(records.data()), stored.data() + 1, records.size() * sizeof(T));
  }

  /** FNV-1a, 64 bits, of @p bytes: the checksum a checkpoint's manifest keeps for each file. */
  unsigned long
  checksum(const std::string &bytes);
} // namespace ember
