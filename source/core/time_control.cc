#include <riprap/core/time_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace riprap {
  void TimeControl::declare_parameters(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    ScopedSubsection section(prm, "simulation");
    prm.declare_entry("start time", "0", Double(), "Simulated time at the start [s].");
    prm.declare_entry(
      "end time", "1", Double(), "Simulated time at which the run stops [s].");
    prm.declare_entry("time step",
                      "0",
                      Double(0),
                      "Fixed time step [s]; 0 adapts the step to 'max cfl'.");
    prm.declare_entry("initial time step",
                      "1e-3",
                      Double(0),
                      "First step of an adaptive run [s], before any velocity is known.");
    prm.declare_entry("min time step",
                      "1e-10",
                      Double(0),
                      "Smallest step an adaptive run may take [s]; a run whose limits "
                      "ask for less has diverged and stops (exit code 4).");
    prm.declare_entry(
      "max time step", "1", Double(0), "Largest step an adaptive run may take [s].");
    prm.declare_entry(
      "max cfl",
      "0.5",
      Double(0),
      "Target CFL number dt |u| k / h of an adaptive run (h: shortest cell edge, "
      "k: velocity degree, so h / k is the node spacing).");
    prm.declare_entry(
      "max cfl in the light fluid",
      "0",
      Double(0),
      "Target CFL number at the points where a two-phase flow's density is below a "
      "tenth of the way from the light fluid's to the heavy one's (the air); 'max cfl' "
      "holds at the others; 0: 'max cfl'. The convection is implicit, so this bounds "
      "the air's time error, not stability; 'phases/max substeps' lets the phase "
      "transport follow. At least 'max cfl'.");
    prm.declare_entry(
      "max step growth",
      "1.2",
      Double(1, 2.4),
      "Largest ratio of a step to the previous one (BDF2 needs < 2.414).");
  }

  void TimeControl::parse_parameters(const ParameterFile &file)
  {
    auto            &prm = file.handler();
    ScopedSubsection section(prm, "simulation");
    start_time   = prm.get_double("start time");
    end_time     = prm.get_double("end time");
    fixed_step   = prm.get_double("time step");
    initial_step = prm.get_double("initial time step");
    min_step     = prm.get_double("min time step");
    max_step     = prm.get_double("max time step");
    target_cfl   = prm.get_double("max cfl");
    light_cfl    = prm.get_double("max cfl in the light fluid");
    if (light_cfl == 0)
      light_cfl = target_cfl;
    max_growth = prm.get_double("max step growth");
    if (end_time <= start_time)
      file.fail("simulation/end time",
                "the end time " + format_number(end_time) +
                  " must be later than the start time " + format_number(start_time));
    if (fixed_step == 0 && target_cfl <= 0)
      file.fail("simulation/max cfl", "an adaptive time step needs a positive max cfl");
    if (light_cfl < target_cfl)
      file.fail("simulation/max cfl in the light fluid",
                "must be 0 or at least 'max cfl' (" + format_number(target_cfl) + ")");
    if (fixed_step == 0 && (min_step <= 0 || min_step > max_step))
      file.fail("simulation/min time step", "needs 0 < min time step <= max time step");
    if (fixed_step == 0 && initial_step <= 0)
      file.fail("simulation/initial time step", "must be positive");
    time  = start_time;
    steps = 0;
  }

  double TimeControl::next_step(const double cfl_rate,
                                const double other_limit,
                                const double dense_cfl_rate) const
  {
    double dt = fixed_step;
    if (dt == 0)
      {
        const double dense_rate = dense_cfl_rate < 0 ? cfl_rate : dense_cfl_rate;
        const double cfl_limit =
          (steps == 0 || cfl_rate <= 0)
            ? initial_step
            : std::min(light_cfl / cfl_rate,
                       dense_rate > 0 ? target_cfl / dense_rate
                                      : std::numeric_limits<double>::max());
        const double limit = std::min(cfl_limit, other_limit);
        if (limit < min_step)
          {
            std::ostringstream message;
            message << "at t = " << time << " s "
                    << (cfl_limit <= other_limit ? "the CFL number"
                                                 : "another limit of the model")
                    << " asks for a step of " << limit << " s, below 'min time step' ("
                    << min_step
                    << " s): the flow has diverged (a smaller 'max cfl' or the "
                       "stabilisation of the momentum step may help)";
            AssertThrow(false, dealii::ExcMessage(message.str()));
          }
        dt = limit;
        if (steps > 0)
          dt = std::min(dt, max_growth * last_step);
        dt = std::clamp(dt, min_step, max_step);
      }
    else
      dt = std::min(dt, other_limit);
    // Land on the end time instead of overshooting it or leaving a sliver; an adaptive
    // run takes the last two steps alike, since a last step far shorter than the one
    // before upsets BDF2 and the pressure (a sphere's force jumped by a third after a
    // step of 7.7e-5 s that followed steps of 4.4 ms).
    const double remaining = end_time - time;
    if (dt >= remaining * (1 - 1e-12) || remaining - dt < 1e-3 * dt)
      dt = remaining;
    else if (fixed_step == 0 && remaining < 2 * dt)
      dt = remaining / 2;
    return dt;
  }

  void TimeControl::advance(const double dt)
  {
    time += dt;
    last_step = dt;
    ++steps;
  }

  bool TimeControl::finished() const
  {
    return time >= end_time - 1e-12 * std::max(1.0, std::abs(end_time));
  }

  double TimeControl::current_time() const
  {
    return time;
  }

  double TimeControl::previous_step() const
  {
    return last_step;
  }

  unsigned int TimeControl::step_number() const
  {
    return steps;
  }

  double TimeControl::end() const
  {
    return end_time;
  }

  void TimeControl::restore(const double       saved_time,
                            const unsigned int saved_steps,
                            const double       saved_previous_step)
  {
    time      = saved_time;
    steps     = saved_steps;
    last_step = saved_previous_step;
  }
} // namespace riprap
