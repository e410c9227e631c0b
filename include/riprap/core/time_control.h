#pragma once

#include <riprap/core/parameter_file.h>

#include <limits>

namespace riprap {
  /**
   * Simulated time and the choice of the time step: a fixed step, or one adapted to a
   * maximum CFL number within bounds. The step grows by at most `max growth` per step
   * (BDF2 with variable steps is zero-stable for ratios below 1 + sqrt(2)) and the last
   * step is shortened to land on the end time.
   */
  class TimeControl
  {
  public:
    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(const ParameterFile &file);

    /**
     * The next step given the largest ratio |u| k / h over the mesh (so that
     * CFL = dt * cfl_rate) and the largest step other parts of the model allow
     * (@p other_limit, e.g. the phase transport's). @p dense_cfl_rate is the largest
     * ratio at the points outside the light fluid (negative: nowhere light):
     * `max cfl` holds there, `max cfl in the light fluid` everywhere. For a fixed step,
     * the rates are only used for reporting. Throws when a limit asks for less than
     * `min time step`: the run has diverged, and would otherwise creep on forever.
     */
    double next_step(double cfl_rate,
                     double other_limit    = std::numeric_limits<double>::max(),
                     double dense_cfl_rate = -1) const;

    /// Record a completed step of length @p dt.
    void advance(double dt);

    bool         finished() const;
    double       current_time() const;
    double       previous_step() const;
    unsigned int step_number() const;
    double       end() const;

    /// Restore the counters written into a checkpoint.
    void restore(double time, unsigned int step_number, double previous_step);

  private:
    double       start_time   = 0;
    double       end_time     = 1;
    double       fixed_step   = 0;
    double       initial_step = 1e-3;
    double       min_step     = 1e-10;
    double       max_step     = 1;
    double       target_cfl   = 0.5;
    double       light_cfl    = 0.5;
    double       max_growth   = 1.2;
    double       time         = 0;
    double       last_step    = 0;
    unsigned int steps        = 0;
  };
} // namespace riprap
