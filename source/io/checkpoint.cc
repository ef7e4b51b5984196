#include <deal.II/base/mpi.templates.h>

#include <ember/base/input_error.h>
#include <ember/base/scene.h>
#include <ember/io/checkpoint.h>
#include <ember/io/state_archive.h>

#include <cstdio>
#include <set>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace ember
{
  namespace fs = std::filesystem;

  namespace
  {
    const std::string manifest_mark = "ember checkpoint 1";

    /** The whole of @p file; throws InputError naming it when it cannot be read. */
    std::string
    read_whole(const std::string &file)
    {
      std::ifstream in(file, std::ios::binary);
      require_input(static_cast<bool>(in), "cannot read checkpoint file '" + file + "'");
      std::ostringstream bytes;
      bytes << in.rdbuf();
      return bytes.str();
    }

    /** The message of the lowest rank that has one, on every rank; throw it as @p Error. */
    template <class Error>
    void
    fail_together(const std::string &message, MPI_Comm comm)
    {
      for (const auto &m : dealii::Utilities::MPI::all_gather(comm, message))
        if (!m.empty())
          throw Error(m);
    }

    /** Run @p check and return the InputError message it throws ("" if none). */
    template <class Check>
    std::string
    message_of(const Check &check)
    {
      try
        {
          check();
        }
      catch (const InputError &e)
        {
          return e.what();
        }
      return "";
    }

    void
    write_manifest(const CheckpointManifest &m, const std::string &file)
    {
      std::ofstream out(file);
      out << manifest_mark << '\n'
          << "ember_version: " << m.ember_version << '\n'
          << "dimension: " << m.dimension << '\n'
          << "ranks: " << m.ranks << '\n'
          << "step: " << m.step << '\n'
          << "time: " << std::hexfloat << m.time << std::defaultfloat << '\n'
          << "scene_folder: " << m.scene_folder << '\n';
      for (const auto &o : m.overrides)
        out << "override: " << o << '\n';
      for (const auto &[name, record] : m.files)
        out << "file: " << name << ' ' << record.size << ' ' << record.checksum << '\n';
      out.close();
      if (!out)
        throw RunError("could not write the checkpoint manifest '" + file + "' (disk full?)");
    }

    CheckpointManifest
    read_manifest(const std::string &file)
    {
      const std::string  text = read_whole(file);
      std::istringstream in(text);
      std::string        line;
      require_input(std::getline(in, line) && line == manifest_mark,
                    "'" + file + "' is not an Ember checkpoint manifest (its first line is not '" + manifest_mark + "')");
      CheckpointManifest m;
      std::set<std::string> seen;
      while (std::getline(in, line))
        {
          const auto colon = line.find(": ");
          require_input(colon != std::string::npos, "checkpoint manifest '" + file + "': cannot read line '" + line + "'");
          const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
          seen.insert(key);
          std::istringstream v(value);
          if (key == "ember_version")
            m.ember_version = value;
          else if (key == "dimension")
            v >> m.dimension;
          else if (key == "ranks")
            v >> m.ranks;
          else if (key == "step")
            v >> m.step;
          else if (key == "time")
            m.time = std::strtod(value.c_str(), nullptr);
          else if (key == "scene_folder")
            m.scene_folder = value;
          else if (key == "override")
            m.overrides.push_back(value);
          else if (key == "file")
            {
              std::string name;
              CheckpointManifest::FileRecord record;
              v >> name >> record.size >> record.checksum;
              require_input(!v.fail(), "checkpoint manifest '" + file + "': cannot read line '" + line + "'");
              m.files[name] = record;
            }
          else
            throw InputError("checkpoint manifest '" + file + "': unknown entry '" + key + "'");
          require_input(!v.fail(), "checkpoint manifest '" + file + "': cannot read line '" + line + "'");
        }
      for (const std::string required : {"ember_version", "dimension", "ranks", "step", "time", "scene_folder"})
        require_input(seen.count(required) > 0,
                      "checkpoint manifest '" + file + "' has no '" + required + "' (truncated?)");
      require_input(m.files.count("scene.prm") > 0, "checkpoint manifest '" + file + "' lists no scene.prm (truncated?)");
      return m;
    }

    /** The bytes of @p name in @p folder, checked against the manifest's size and checksum. */
    std::string
    read_checked(const std::string &folder, const CheckpointManifest &m, const std::string &name)
    {
      const auto record = m.files.find(name);
      require_input(record != m.files.end(),
                    "checkpoint '" + folder + "': the manifest lists no " + name + " (truncated manifest?)");
      const std::string file  = folder + "/" + name;
      const std::string bytes = read_whole(file);
      require_input(bytes.size() == record->second.size,
                    "checkpoint file '" + file + "' is " + std::to_string(bytes.size()) + " bytes; the manifest says " +
                      std::to_string(record->second.size) + " (truncated, or written over?)");
      require_input(checksum(bytes) == record->second.checksum,
                    "checkpoint file '" + file + "' does not match its checksum in the manifest (corrupted)");
      return bytes;
    }

    /** Write @p bytes to @p file; the size and checksum the manifest keeps for it. */
    CheckpointManifest::FileRecord
    write_bytes(const std::string &bytes, const std::string &file, std::string &error)
    {
      std::ofstream out(file, std::ios::binary);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      out.close();
      if (!out)
        error = "could not write checkpoint file '" + file + "' (disk full?)";
      return {bytes.size(), checksum(bytes)};
    }
  } // namespace

  void
  refuse_together(const std::string &message, MPI_Comm comm)
  {
    fail_together<InputError>(message, comm);
  }

  std::string
  CheckpointManifest::rank_file(const unsigned int rank)
  {
    std::ostringstream name;
    name << "rank-" << std::setw(4) << std::setfill('0') << rank << ".bin";
    return name.str();
  }

  void
  CheckpointWriter::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Checkpoint interval",
                      "0",
                      dealii::Patterns::Integer(0),
                      "Write a checkpoint (<output>/checkpoint, replacing the previous one) every this many steps; "
                      "0: not by steps. Resume with ember --resume <output>/checkpoint.");
    prm.declare_entry("Checkpoint wall interval",
                      "0",
                      dealii::Patterns::Double(0),
                      "Write a checkpoint after the first step that ends this many minutes of wall-clock time after "
                      "the last one (or the start); 0: not by wall-clock time.");
    prm.leave_subsection();
  }

  CheckpointWriter::CheckpointWriter(const Scene &scene, const std::string &output_directory, const unsigned int dim,
                                     MPI_Comm comm)
    : scene(scene)
    , folder(output_directory)
    , dim(dim)
    , comm(comm)
    , step_interval(scene.get_integer("Output/Checkpoint interval"))
    , wall_interval_seconds(60 * scene.get_nonnegative_double("Output/Checkpoint wall interval"))
    , last_written(std::chrono::steady_clock::now())
  {}

  bool
  CheckpointWriter::enabled() const
  {
    return step_interval > 0 || wall_interval_seconds > 0;
  }

  bool
  CheckpointWriter::due(const unsigned long step) const
  {
    if (step_interval > 0 && step % step_interval == 0)
      return true;
    if (wall_interval_seconds <= 0)
      return false;
    // Rank 0's clock decides, so every rank writes the same checkpoint.
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_written).count();
    return dealii::Utilities::MPI::broadcast(comm, elapsed >= wall_interval_seconds, 0);
  }

  void
  CheckpointWriter::write(const StateArchive &state, const unsigned long step, const double time,
                          const std::string &time_series)
  {
    const auto         start   = std::chrono::steady_clock::now();
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
    const std::string  fresh   = folder + "/checkpoint.new";
    if (rank == 0)
      {
        fs::remove_all(fresh);
        fs::create_directories(fresh);
      }
    MPI_Barrier(comm);

    std::string error;
    const auto  record  = write_bytes(state.bytes(), fresh + "/" + CheckpointManifest::rank_file(rank), error);
    const auto  records = dealii::Utilities::MPI::gather(comm, std::make_pair(record.size, record.checksum), 0);
    fail_together<RunError>(error, comm);
    if (rank == 0)
      error = complete_on_root(records, step, time, time_series);
    fail_together<RunError>(error, comm);
    last_written = std::chrono::steady_clock::now();
    seconds += std::chrono::duration<double>(last_written - start).count();
    ++n_written;
  }

  std::string
  CheckpointWriter::complete_on_root(const std::vector<std::pair<unsigned long, unsigned long>> &rank_records,
                                     const unsigned long                                        step,
                                     const double                                               time,
                                     const std::string &                                        time_series)
  {
    const std::string current = folder + "/checkpoint", fresh = current + ".new", old = current + ".old";
    std::string       error;
    try
      {
        CheckpointManifest m;
        m.ember_version = EMBER_VERSION;
        m.dimension     = dim;
        m.ranks         = rank_records.size();
        m.step          = step;
        m.time          = time;
        m.scene_folder  = scene.relative_path_base();
        for (const auto &[path, value] : scene.overrides())
          m.overrides.push_back(path + "=" + value);
        for (unsigned int r = 0; r < rank_records.size(); ++r)
          m.files[CheckpointManifest::rank_file(r)] = {rank_records[r].first, rank_records[r].second};
        m.files["scene.prm"] = write_bytes(read_whole(scene.file()), fresh + "/scene.prm", error);
        if (!time_series.empty() && fs::exists(time_series))
          m.files["time_series.csv"] = write_bytes(read_whole(time_series), fresh + "/time_series.csv", error);
        if (!error.empty())
          return error;
        // The manifest comes last: a folder without one is not a checkpoint.
        write_manifest(m, fresh + "/manifest.txt");
        if (fs::exists(current))
          fs::rename(current, old);
        fs::rename(fresh, current);
        fs::remove_all(old);
        last_bytes = 0;
        for (const auto &[name, f] : m.files)
          last_bytes += f.size;
      }
    catch (const std::exception &e)
      {
        error = std::string("could not write the checkpoint: ") + e.what();
      }
    return error;
  }

  JsonValue
  CheckpointWriter::statistics() const
  {
    JsonValue s       = JsonValue::object();
    s["written"]      = n_written;
    s["bytes"]        = dealii::Utilities::MPI::broadcast(comm, last_bytes, 0);
    s["seconds"]      = seconds;
    s["folder"]       = folder + "/checkpoint";
    return s;
  }

  CheckpointReader::CheckpointReader(const std::string &folder, MPI_Comm comm)
    : path(folder)
  {
    const std::string manifest_file = folder + "/manifest.txt";
    fail_together<InputError>(message_of([&]() {
                                require_input(fs::is_directory(folder),
                                              "--resume " + folder + ": no such checkpoint folder");
                                require_input(fs::exists(manifest_file),
                                              "--resume " + folder +
                                                ": no manifest.txt (not a checkpoint, or one whose writing was cut "
                                                "short; checkpoint.old next to it may be complete)");
                                contents = read_manifest(manifest_file);
                              }),
                              comm);
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
    require_input(contents.ranks == n_ranks,
                  "checkpoint '" + folder + "' was written by " + std::to_string(contents.ranks) +
                    " MPI rank(s); this run has " + std::to_string(n_ranks) + ": resume it with mpirun -np " +
                    std::to_string(contents.ranks) + " (a checkpoint holds each rank's share of the mesh as that "
                    "run partitioned it)");
    fail_together<InputError>(message_of([&]() {
                                if (rank == 0)
                                  for (const auto &[name, record] : contents.files)
                                    if (name.rfind("rank-", 0) != 0)
                                      read_checked(folder, contents, name);
                                const std::string own = CheckpointManifest::rank_file(rank);
                                rank_state = std::make_unique<StateArchive>(read_checked(folder, contents, own),
                                                                            folder + "/" + own);
                              }),
                              comm);
  }

  CheckpointReader::~CheckpointReader() = default;

  const CheckpointManifest &
  CheckpointReader::manifest() const
  {
    return contents;
  }

  const std::string &
  CheckpointReader::folder() const
  {
    return path;
  }

  std::string
  CheckpointReader::scene_file() const
  {
    return path + "/scene.prm";
  }

  std::string
  CheckpointReader::time_series_file() const
  {
    return contents.files.count("time_series.csv") > 0 ? path + "/time_series.csv" : "";
  }

  const StateArchive &
  CheckpointReader::state() const
  {
    return *rank_state;
  }
} // namespace ember
