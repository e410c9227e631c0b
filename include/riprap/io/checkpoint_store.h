#pragma once

#include <deal.II/base/mpi.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace riprap {
  /**
   * Checkpoints in `<directory>/checkpoint-<step>/`, written atomically: everything goes
   * into a temporary folder that is renamed when complete, then the file `latest` is
   * replaced (written beside and renamed) to name it. The last two are kept, so a
   * crash while writing leaves the previous one intact.
   *
   * A checkpoint holds the files of Triangulation::save (mesh and attached vectors)
   * under the prefix mesh_prefix() and a text file of named values.
   */
  class CheckpointStore
  {
  public:
    CheckpointStore(const std::string &directory, MPI_Comm communicator);

    /// Empty the temporary folder; returns the prefix to pass to Triangulation::save.
    std::string begin();

    /// Write @p values beside the mesh, publish the checkpoint, drop older ones.
    void commit(unsigned int step, const std::map<std::string, std::string> &values);

    bool exists() const;

    /// Prefix to pass to Triangulation::load, and the named values, of the latest.
    std::string                        latest_mesh_prefix() const;
    std::map<std::string, std::string> latest_values() const;

  private:
    std::string latest_folder() const;

    std::string directory;
    MPI_Comm    communicator;
  };

  /// A number as checkpoint text, every digit kept.
  std::string exact_text(double value);

  /// Numbers as checkpoint text (separated by blanks), every digit kept, and back.
  std::string         numbers_text(const std::vector<double> &values);
  std::vector<double> numbers_of(const std::string &text);

  /// Output records (time, file) as checkpoint text, and back.
  std::string output_records_text(
    const std::vector<std::pair<double, std::string>> &records);
  std::vector<std::pair<double, std::string>> output_records_from_text(
    const std::string &text);
} // namespace riprap
