#pragma once

#include <riprap/core/parameter_file.h>
#include <riprap/io/csv_series.h>
#include <riprap/scene/quantities_of_interest.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <mpi.h>

#include <map>
#include <string>
#include <vector>

namespace riprap {
  /// How a run ended and what it cost, for its summary.
  struct RunOutcome
  {
    /// finished, outside tolerance (a quantity or check), stopped (a signal or
    /// `interrupt after steps`; resumable) or failed.
    std::string status;
    /// Why a run failed.
    std::string message;
    /// Steps since the start, also those of the runs this one resumes.
    unsigned int steps = 0;
    /// The time series; null where the run failed before it had one.
    const CsvSeries *series = nullptr;
    /// Wall time per timer section on rank 0 [s].
    std::map<std::string, double> sections;
    std::vector<QuantityResult>   quantities;
  };

  /**
   * summary.json in a run's output folder: the scene file and its SHA-256, the
   * overrides, riprap's version, the date, ranks and threads, final time, steps,
   * min/mean/max of the CSV's cells and DoFs, wall time, core-seconds, peak memory per
   * rank, the time per timer section and each quantity of interest with its reference
   * and relative error. `riprap study` reads it.
   */
  class RunSummary
  {
  public:
    /// Notes the date and starts the wall clock: construct it as the run starts.
    explicit RunSummary(const ParameterFile &file);

    /// The run resumes runs that took @p seconds of wall time before.
    void add_earlier_wall_time(double seconds);

    /// Wall time of this run and of the runs it resumes [s], for checkpoints.
    double wall_time() const;

    /**
     * Write @p directory/summary.json (rank 0). @p collective: every rank calls, so
     * that each rank's peak memory is known; otherwise (a failure on the way) only the
     * calling rank's memory is given, and only rank 0 writes.
     */
    void write(const RunOutcome  &outcome,
               const std::string &directory,
               MPI_Comm           communicator,
               bool               collective) const;

    /// A run that failed with @p error on this rank: the summary with its reason
    /// (not collective).
    void write_failure(RunOutcome            outcome,
                       const std::exception &error,
                       const std::string    &directory,
                       MPI_Comm              communicator) const;

    /**
     * A run that reached its end: evaluate @p quantities over the outcome's series,
     * print their verdicts on @p out, write the summary (finished, or outside
     * tolerance). Collective; the run's exit code, 0 or 2.
     */
    int finish(const QuantitiesOfInterest &quantities,
               RunOutcome                  outcome,
               dealii::ConditionalOStream &out,
               const std::string          &directory,
               MPI_Comm                    communicator) const;

  private:
    const ParameterFile &file;
    std::string          start_date;
    dealii::Timer        clock;
    double               earlier_wall_time = 0;
  };
} // namespace riprap
