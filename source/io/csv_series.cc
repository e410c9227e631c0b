#include <riprap/io/csv_series.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace riprap {
  CsvSeries::CsvSeries(const std::string              &file_name,
                       const std::vector<std::string> &columns,
                       const MPI_Comm                  communicator,
                       const unsigned int              rows_to_keep,
                       const bool                      resume)
      : columns(columns)
      , values_by_column(columns.size())
      , writer(dealii::Utilities::MPI::this_mpi_process(communicator) == 0)
  {
    // Every rank keeps the kept rows: checks at the end of a run read them.
    std::vector<std::string> kept_lines;
    if (resume)
      {
        std::ifstream in(file_name);
        std::string   line;
        std::getline(in, line); // header
        while (kept_lines.size() < rows_to_keep && std::getline(in, line))
          kept_lines.push_back(line);
        AssertThrow(kept_lines.size() == rows_to_keep,
                    dealii::ExcMessage("the CSV file " + file_name +
                                       " has fewer rows than the checkpoint recorded"));
        for (const auto &kept : kept_lines)
          {
            std::istringstream row(kept);
            std::string        cell;
            for (auto &column : values_by_column)
              {
                std::getline(row, cell, ',');
                column.push_back(std::stod(cell));
              }
          }
        rows = rows_to_keep;
      }
    MPI_Barrier(communicator);
    if (!writer)
      return;
    out.open(file_name, std::ios::trunc);
    AssertThrow(out, dealii::ExcMessage("cannot write " + file_name));
    for (unsigned int c = 0; c < columns.size(); ++c)
      out << (c ? "," : "") << columns[c];
    out << '\n';
    for (const auto &kept : kept_lines)
      out << kept << '\n';
    out.flush();
  }

  void CsvSeries::add_row(const std::vector<double> &values)
  {
    Assert(values.size() == columns.size(), dealii::ExcInternalError());
    for (unsigned int c = 0; c < values.size(); ++c)
      values_by_column[c].push_back(values[c]);
    ++rows;
    if (!writer)
      return;
    out << std::setprecision(10);
    for (unsigned int c = 0; c < values.size(); ++c)
      out << (c ? "," : "") << values[c];
    out << '\n';
    out.flush();
  }

  unsigned int CsvSeries::n_rows() const
  {
    return rows;
  }

  bool CsvSeries::has_column(const std::string &name) const
  {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  }

  const std::vector<double> &CsvSeries::column(const std::string &name) const
  {
    const auto position = std::find(columns.begin(), columns.end(), name);
    AssertThrow(position != columns.end(), dealii::ExcMessage("no CSV column " + name));
    return values_by_column[position - columns.begin()];
  }
} // namespace riprap
