// Parameter-file plumbing and time control: the line of every key is known (so that
// checks after parsing can name it), lists parse, bad numbers are refused, and the
// adaptive step obeys the CFL target, the growth limit, the bounds and lands on the
// end time.
#include <riprap/core/input_error.h>
#include <riprap/core/parameter_file.h>
#include <riprap/core/time_control.h>

#include <algorithm>
#include <fstream>
#include <iostream>

namespace {
  void declare(dealii::ParameterHandler &prm, const std::set<std::string> &)
  {
    riprap::TimeControl::declare_parameters(prm);
  }
} // namespace

int main()
{
  std::ofstream         out("output");
  const std::string     text = "# comment\n"
                               "subsection simulation\n"
                               "  set end time   =   1.0   # trailing comment\n"
                               "  set max cfl = 0.5\n"
                               "  set max time step = 0.1\n"
                               "end\n";
  riprap::ParameterFile file("inline.prm", text, declare);
  out << "line of end time: " << file.line_of("simulation/end time") << '\n';
  out << "line of max cfl: " << file.line_of("simulation/max cfl") << '\n';
  out << "line of an unset key: " << file.line_of("simulation/start time") << '\n';
  out << "subsection opened: " << file.subsections().count("simulation") << '\n';

  const auto numbers = riprap::parse_numbers(" 1, -2.5 ,3e-2");
  out << "numbers: " << numbers.size() << ' ' << numbers[0] << ' ' << numbers[1] << ' '
      << numbers[2] << '\n';
  try
    {
      riprap::parse_numbers("1, 2x");
      out << "'2x' accepted\n";
    }
  catch (const std::invalid_argument &error)
    {
      out << "refused: " << error.what() << '\n';
    }
  try
    {
      file.fail("simulation/max cfl", "example");
    }
  catch (const riprap::InputError &error)
    {
      out << "message: " << error.what() << '\n';
    }

  riprap::TimeControl time;
  time.parse_parameters(file);
  // First step: the initial step; then CFL-limited, growth-limited, bounded.
  const double first = time.next_step(100);
  time.advance(first);
  out << "first step " << first << '\n';
  const double limited = time.next_step(50); // 0.5 / 50 = 0.01 > 1.2 * 0.001
  out << "growth-limited step " << limited << '\n';
  time.advance(limited);
  // A slow flow: the CFL allows huge steps, growth and 'max time step' bound them.
  // The end time is not a whole number of those steps: the last two share the rest.
  double largest = 0, before_last = 0;
  while (!time.finished() && time.step_number() < 100000)
    {
      const double dt = time.next_step(1e-6);
      largest         = std::max(largest, dt);
      before_last     = time.previous_step();
      time.advance(dt);
    }
  out << "largest step " << largest << '\n';
  out << "finished at t = " << time.current_time() << " after " << time.step_number()
      << " steps, last two steps " << before_last << ' ' << time.previous_step() << '\n';

  // The light fluid's own target: 'max cfl' binds where the fluid is dense, the looser
  // target over the whole mesh; below 'max cfl' it is refused.
  const auto two_targets = [&](const std::string &light) {
    return riprap::ParameterFile("light.prm",
                                 "subsection simulation\n"
                                 "  set max cfl = 0.5\n"
                                 "  set max cfl in the light fluid = " +
                                   light + "\nend\n",
                                 declare);
  };
  riprap::TimeControl light_time;
  light_time.parse_parameters(two_targets("2"));
  light_time.advance(light_time.next_step(1));
  out << "air fastest: " << light_time.next_step(10000, 1, 500) << '\n';   // 2 / 10000
  out << "water fastest: " << light_time.next_step(1000, 1, 1000) << '\n'; // 0.5 / 1000
  out << "no water: " << light_time.next_step(4000, 1, 0) << '\n';         // 2 / 4000
  try
    {
      riprap::TimeControl refused;
      refused.parse_parameters(two_targets("0.3"));
      out << "0.3 accepted\n";
    }
  catch (const riprap::InputError &error)
    {
      out << "message: " << error.what() << '\n';
    }
  return 0;
}
