#include <riprap/core/sha256.h>
#include <riprap/core/version.h>
#include <riprap/io/atomic_file.h>
#include <riprap/io/json_text.h>
#include <riprap/scene/run_summary.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

namespace riprap {
  namespace {
    std::string utc_now()
    {
      const std::time_t now = std::time(nullptr);
      char              text[32];
      std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      return text;
    }

    // min, mean (over the rows) and max of a column.
    std::string column_range(const std::vector<double> &values)
    {
      const auto [low, high] = std::minmax_element(values.begin(), values.end());
      return json_object(
        {{"min", json_number(*low)},
         {"mean",
          json_number(std::accumulate(values.begin(), values.end(), 0.0) /
                      values.size())},
         {"max", json_number(*high)}},
        2);
    }

    std::string optional_number(const std::optional<double> &value)
    {
      return value ? json_number(*value) : "null";
    }

    std::string quantity_json(const QuantityResult &result)
    {
      std::vector<std::pair<std::string, std::string>> members{
        {"name", json_string(result.name)},
        {"definition", json_string(result.definition)},
        {"value", optional_number(result.value)}};
      if (!result.value)
        members.emplace_back("undefined because", json_string(result.undefined_reason));
      members.insert(
        members.end(),
        {{"reference", optional_number(result.reference)},
         {"relative error", optional_number(result.relative_error())},
         {"accepted low", optional_number(result.low)},
         {"accepted high", optional_number(result.high)},
         {"within tolerance",
          result.has_tolerance() ? (result.accepted() ? "true" : "false") : "null"}});
      return json_object(members, 4);
    }
  } // namespace

  namespace {
    // The message of @p error without deal.II's frame (file, line, stack trace).
    std::string failure_reason(const std::exception &error)
    {
      const auto *deal_ii = dynamic_cast<const dealii::ExceptionBase *>(&error);
      if (deal_ii == nullptr)
        return error.what();
      std::ostringstream info;
      deal_ii->print_info(info);
      // One line: deal.II wraps its messages.
      std::string        reason, word;
      std::istringstream words(info.str());
      while (words >> word)
        reason += (reason.empty() ? "" : " ") + word;
      return reason;
    }
  } // namespace

  RunSummary::RunSummary(const ParameterFile &file)
      : file(file)
      , start_date(utc_now())
  {}

  void RunSummary::add_earlier_wall_time(const double seconds)
  {
    earlier_wall_time += seconds;
  }

  double RunSummary::wall_time() const
  {
    return earlier_wall_time + clock.wall_time();
  }

  void RunSummary::write(const RunOutcome  &outcome,
                         const std::string &directory,
                         const MPI_Comm     communicator,
                         const bool         collective) const
  {
    dealii::Utilities::System::MemoryStats memory;
    dealii::Utilities::System::get_memory_stats(memory);
    std::vector<unsigned long> peak_kib{memory.VmHWM};
    if (collective)
      peak_kib = dealii::Utilities::MPI::gather(communicator, memory.VmHWM, 0);
    if (dealii::Utilities::MPI::this_mpi_process(communicator) != 0)
      return;

    const unsigned int ranks   = dealii::Utilities::MPI::n_mpi_processes(communicator);
    const unsigned int threads = dealii::MultithreadInfo::n_threads();
    std::vector<std::string> overrides, peak_mib, quantities;
    for (const auto &text : file.overrides())
      overrides.push_back(json_string(text));
    for (const auto kib : peak_kib)
      peak_mib.push_back(json_number(kib / 1024.0));
    for (const auto &result : outcome.quantities)
      quantities.push_back(quantity_json(result));
    std::vector<std::pair<std::string, std::string>> sections;
    for (const auto &[name, seconds] : outcome.sections)
      sections.emplace_back(name, json_number(seconds));

    std::vector<std::pair<std::string, std::string>> members{
      {"scene", json_string(file.file_name())},
      // Of the text the run read, even if the file has changed since.
      {"scene sha256", json_string(sha256_hex(file.text()))},
      {"overrides", json_array(overrides, 2)},
      {"riprap version", json_string(version())},
      {"date", json_string(start_date)},
      {"dimension", json_number(file.handler().get_integer("dimension"))},
      {"mpi ranks", json_number(ranks)},
      {"threads per rank", json_number(threads)},
      {"status", json_string(outcome.status)}};
    if (!outcome.message.empty())
      members.emplace_back("message", json_string(outcome.message));
    if (outcome.series && outcome.series->n_rows() > 0)
      {
        members.emplace_back("final time",
                             json_number(outcome.series->column("time").back()));
        members.emplace_back("csv rows", json_number(outcome.series->n_rows()));
      }
    members.emplace_back("steps", json_number(outcome.steps));
    if (outcome.series && outcome.series->n_rows() > 0)
      for (const char *column : {"cells", "dofs"})
        if (outcome.series->has_column(column))
          members.emplace_back(column, column_range(outcome.series->column(column)));
    members.insert(members.end(),
                   {{"wall time", json_number(wall_time())},
                    {"core seconds", json_number(wall_time() * ranks * threads)},
                    {"peak memory per rank MiB", json_array(peak_mib, 2)},
                    {"timer sections on rank 0", json_object(sections, 2)},
                    {"quantities of interest", json_array(quantities, 2)}});
    // A run may fail before it made its output folder.
    std::filesystem::create_directories(directory);
    write_atomically(directory + "/summary.json", json_object(members) + "\n");
  }

  void RunSummary::write_failure(RunOutcome            outcome,
                                 const std::exception &error,
                                 const std::string    &directory,
                                 const MPI_Comm        communicator) const
  {
    outcome.status  = "failed";
    outcome.message = failure_reason(error);
    write(outcome, directory, communicator, false);
  }

  int RunSummary::finish(const QuantitiesOfInterest &quantities,
                         RunOutcome                  outcome,
                         dealii::ConditionalOStream &out,
                         const std::string          &directory,
                         const MPI_Comm              communicator) const
  {
    outcome.quantities = quantities.evaluate(*outcome.series);
    std::ostringstream verdicts;
    const int exit_code = QuantitiesOfInterest::report(outcome.quantities, verdicts);
    out << verdicts.str();
    outcome.status = exit_code == 0 ? "finished" : "outside tolerance";
    write(outcome, directory, communicator, true);
    return exit_code;
  }
} // namespace riprap
