#pragma once

#include <deal.II/base/mpi.h>

#include <fstream>
#include <string>
#include <vector>

namespace riprap {
  /**
   * A CSV time series written by rank 0, one row per call, flushed at once so that a
   * killed run leaves every completed row. Resuming keeps the header and the first
   * rows (those the checkpoint had) and appends after them.
   */
  class CsvSeries
  {
  public:
    CsvSeries(const std::string              &file_name,
              const std::vector<std::string> &columns,
              MPI_Comm                        communicator,
              unsigned int                    rows_to_keep = 0,
              bool                            resume       = false);

    void add_row(const std::vector<double> &values);

    unsigned int n_rows() const;

    bool has_column(const std::string &name) const;

    /// The values of one column over all rows written so far by this run and kept.
    const std::vector<double> &column(const std::string &name) const;

  private:
    std::vector<std::string>         columns;
    std::vector<std::vector<double>> values_by_column;
    std::ofstream                    out;
    bool                             writer;
    unsigned int                     rows = 0;
  };
} // namespace riprap
