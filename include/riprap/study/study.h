#pragma once

#include <riprap/core/parameter_file.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace riprap {
  /// Declare the keys of a study file; @p opened: the subsections it opens (one
  /// `sweep <name>` each).
  void declare_study_parameters(dealii::ParameterHandler    &prm,
                                const std::set<std::string> &opened);

  /**
   * `riprap study STUDY.prm`: a base scene run over every combination of one or more
   * parameter sweeps, each run a separate riprap process (on `ranks` MPI ranks) with
   * the sweep's values given as `--set` overrides. It writes study.csv (one row a
   * run: the swept values, the cost from the run's summary.json, each quantity of
   * interest with its reference, error and, along a refinement sweep, the observed
   * order) and study.png (error against core-seconds). Runs whose summary says they
   * finished with the same scene and overrides are not redone; a run that fails is a
   * row with its failure.
   */
  class Study
  {
  public:
    /// @p executable: the riprap program the runs use.
    Study(const ParameterFile &file, const std::string &executable);

    /// Run what is not done; 0 when every run reached its end (within tolerance or
    /// not), 2 when one failed.
    int run();

  private:
    struct Sweep
    {
      std::string              name;
      std::vector<std::string> labels;
      /// The `--set` texts of each label, `{<sweep>}` not yet replaced.
      std::vector<std::vector<std::string>> settings;
      bool                                  refinement = false;
      /// Values without a parameter: they serve only as `{<sweep>}` in variants.
      bool placeholder = false;
    };

    struct Quantity
    {
      std::optional<double> value, reference, error, tolerance, order;
      std::optional<bool>   within_tolerance;
    };

    struct Member
    {
      std::vector<unsigned int>     choice; ///< a label index per sweep
      std::string                   id;
      std::string                   scene;
      std::vector<std::string>      overrides;
      std::string                   directory;
      std::string                   status, message;
      int                           exit_status = 0;
      bool                          reused      = false;
      std::map<std::string, double> figures; ///< steps, cells_mean, ... from the summary
      std::map<std::string, Quantity> quantities;
    };

    void                parse_sweeps();
    std::vector<Member> make_members() const;
    bool                read_summary(Member &member, bool only_if_current) const;
    void run_member(Member &member, unsigned int number, unsigned int count);
    void add_orders();
    void write_table() const;
    void plot() const;
    std::vector<std::string> quantity_names() const;

    const ParameterFile     &file;
    std::string              executable;
    std::string              folder; ///< the study file's, for relative scene paths
    std::string              base_scene;
    std::string              output_directory;
    std::string              launcher;
    unsigned int             ranks      = 1;
    double                   time_limit = 0;
    std::vector<std::string> common_settings;
    std::vector<Sweep>       sweeps;
    std::vector<Member>      members;
  };

  /// The executable's `study` command: read @p file_name, run the study; 1 on bad
  /// input.
  int run_study_file(const std::string &file_name, const std::string &executable);
} // namespace riprap
