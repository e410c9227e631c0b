#include <riprap/io/checkpoint_store.h>

#include <deal.II/base/exceptions.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace riprap {
  namespace fs = std::filesystem;

  namespace {
    const std::string temporary_name = "checkpoint.tmp";
    const std::string values_name    = "values.txt";
    const std::string mesh_name      = "mesh";
    const std::string latest_name    = "latest";

    // The folder name that the file `latest` in @p root holds.
    std::string latest_name_in(const fs::path &root)
    {
      std::ifstream in(root / latest_name);
      std::string   name;
      in >> name;
      return name;
    }
  } // namespace

  CheckpointStore::CheckpointStore(const std::string &directory,
                                   const MPI_Comm     communicator)
      : directory(directory)
      , communicator(communicator)
  {}

  std::string CheckpointStore::begin()
  {
    const fs::path temporary = fs::path(directory) / temporary_name;
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      {
        fs::remove_all(temporary);
        fs::create_directories(temporary);
      }
    MPI_Barrier(communicator);
    return (temporary / mesh_name).string();
  }

  void CheckpointStore::commit(const unsigned int                        step,
                               const std::map<std::string, std::string> &values)
  {
    MPI_Barrier(communicator);
    if (dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
      {
        const fs::path root      = directory;
        const fs::path temporary = root / temporary_name;
        {
          std::ofstream out(temporary / values_name);
          for (const auto &[key, value] : values)
            out << key << " = " << value << '\n';
          AssertThrow(out, dealii::ExcMessage("cannot write the checkpoint values"));
        }
        char name[32];
        std::snprintf(name, sizeof(name), "checkpoint-%08u", step);
        const std::string previous = exists() ? latest_name_in(root) : "";
        fs::remove_all(root / name);
        fs::rename(temporary, root / name);
        {
          std::ofstream out(root / (latest_name + ".tmp"));
          out << name << '\n';
        }
        fs::rename(root / (latest_name + ".tmp"), root / latest_name);

        // Keep this checkpoint and the one before it; any other (older, or left by an
        // earlier run in the same folder) goes.
        for (const auto &entry : fs::directory_iterator(root))
          {
            const std::string folder = entry.path().filename().string();
            if (entry.is_directory() && folder.rfind("checkpoint-", 0) == 0 &&
                folder != name && folder != previous)
              fs::remove_all(entry.path());
          }
      }
    MPI_Barrier(communicator);
  }

  bool CheckpointStore::exists() const
  {
    return fs::exists(fs::path(directory) / latest_name);
  }

  std::string CheckpointStore::latest_folder() const
  {
    const std::string name = latest_name_in(directory);
    AssertThrow(!name.empty() && fs::exists(fs::path(directory) / name),
                dealii::ExcMessage("no complete checkpoint in " + directory));
    return (fs::path(directory) / name).string();
  }

  std::string CheckpointStore::latest_mesh_prefix() const
  {
    return (fs::path(latest_folder()) / mesh_name).string();
  }

  std::map<std::string, std::string> CheckpointStore::latest_values() const
  {
    std::map<std::string, std::string> values;
    std::ifstream                      in(fs::path(latest_folder()) / values_name);
    std::string                        line;
    while (std::getline(in, line))
      {
        const auto separator = line.find(" = ");
        if (separator != std::string::npos)
          values[line.substr(0, separator)] = line.substr(separator + 3);
      }
    return values;
  }
  std::string exact_text(const double value)
  {
    std::ostringstream out;
    out << std::setprecision(17) << value;
    return out.str();
  }

  std::string numbers_text(const std::vector<double> &values)
  {
    std::string text;
    for (const double value : values)
      text += exact_text(value) + " ";
    return text;
  }

  std::vector<double> numbers_of(const std::string &text)
  {
    std::vector<double> values;
    std::istringstream  in(text);
    std::string         piece;
    while (in >> piece)
      values.push_back(std::stod(piece));
    return values;
  }

  std::string output_records_text(
    const std::vector<std::pair<double, std::string>> &records)
  {
    std::string text;
    for (const auto &[time, name] : records)
      text += exact_text(time) + " " + name + ";";
    return text;
  }

  std::vector<std::pair<double, std::string>> output_records_from_text(
    const std::string &text)
  {
    std::vector<std::pair<double, std::string>> records;
    std::istringstream                          entries(text);
    std::string                                 entry;
    while (std::getline(entries, entry, ';'))
      {
        std::istringstream in(entry);
        double             time;
        std::string        name;
        if (in >> time >> name)
          records.emplace_back(time, name);
      }
    return records;
  }
} // namespace riprap
