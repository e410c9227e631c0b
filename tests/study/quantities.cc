// Quantities of interest and what the run summary is made of: every post-processor on
// signals whose answers are known (a shifted sine, a decay, a parabola), the errors a
// bad definition gives, a quantity's acceptance and exit code, SHA-256 against
// the three examples of FIPS 180-2 and 1000 x 'a' as sha256sum gives it, JSON
// escaping, and `--set` overrides of a parameter file.
#include <riprap/core/input_error.h>
#include <riprap/core/parameter_file.h>
#include <riprap/core/sha256.h>
#include <riprap/core/time_control.h>
#include <riprap/io/csv_series.h>
#include <riprap/io/json_text.h>
#include <riprap/scene/quantities_of_interest.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace {
  const std::vector<std::string> columns{"time", "signal", "decay", "parabola"};

  void evaluate(std::ostream            &out,
                const riprap::CsvSeries &series,
                const std::string       &text)
  {
    out << text << ": ";
    try
      {
        out << std::setprecision(8)
            << riprap::PostProcessorRegistry::create(text, columns)->evaluate(series)
            << '\n';
      }
    catch (const riprap::QuantityUndefined &reason)
      {
        out << "undefined (" << reason.what() << ")\n";
      }
    catch (const std::invalid_argument &error)
      {
        out << "refused (" << error.what() << ")\n";
      }
  }

  void declare_quantities(dealii::ParameterHandler    &prm,
                          const std::set<std::string> &opened)
  {
    riprap::QuantitiesOfInterest::declare_parameters(prm, opened);
  }

  void declare_time(dealii::ParameterHandler &prm, const std::set<std::string> &)
  {
    riprap::TimeControl::declare_parameters(prm);
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::ofstream                            out("output");

  // 2 + 3 sin(2 pi 1.5 t), 1 - exp(-t) and t^2 on t = 0, 0.01, ..., 10.
  riprap::CsvSeries series("series.csv", columns, MPI_COMM_WORLD);
  for (unsigned int i = 0; i <= 1000; ++i)
    {
      const double t = 0.01 * i;
      series.add_row({t, 2 + 3 * std::sin(2 * M_PI * 1.5 * t), 1 - std::exp(-t), t * t});
    }
  for (const char *text : {"final parabola",
                           "final parabola until 5",
                           "max signal after 2",
                           "min signal after 2",
                           "time_of_max signal after 2 until 3",
                           "time_of_min signal after 2 until 3",
                           "mean signal after 2 until 8",
                           "mean parabola",
                           "amplitude signal after 1",
                           "frequency signal after 2",
                           "strouhal signal after 2 length 0.1 speed 1",
                           "at parabola time 3.005",
                           "at parabola time 3",
                           "steady decay span 1 tolerance 1e-3",
                           // undefined for this run
                           "steady decay span 5 tolerance 1e-3",
                           "steady decay span 20",
                           "frequency decay",
                           "at parabola time 20",
                           "max signal after 11",
                           // refused as written
                           "median signal",
                           "max pressure",
                           "max signal before 2",
                           "max signal after",
                           "strouhal signal length 0.1",
                           "max"})
    evaluate(out, series, text);

  // Acceptance: a reference with an absolute or a relative tolerance, a reference
  // alone (reported, never refused), a check's range.
  const std::string definitions =
    "subsection quantities of interest\n"
    "  set checks = max signal 4.9 5.1 after 2; final decay 0 0.5\n"
    "  subsection quantity peak\n"
    "    set value = max signal after 2\n"
    "    set reference = 5\n"
    "    set tolerance = 0.01\n"
    "  end\n"
    "  subsection quantity frequency\n"
    "    set value = frequency signal after 2\n"
    "    set reference = 1.6\n"
    "    set relative tolerance = 0.05\n"
    "  end\n"
    "  subsection quantity never oscillates\n"
    "    set value = frequency decay\n"
    "    set reference = 1\n"
    "    set tolerance = 1\n"
    "  end\n"
    "  subsection quantity energy\n"
    "    set value = mean parabola\n"
    "    set reference = 33\n"
    "  end\n"
    "end\n";
  const riprap::ParameterFile  file("quantities.prm", definitions, declare_quantities);
  riprap::QuantitiesOfInterest quantities;
  quantities.parse_parameters(file, columns);
  std::ostringstream report;
  const int          code =
    riprap::QuantitiesOfInterest::report(quantities.evaluate(series), report);
  out << report.str() << "exit code " << code << '\n';

  out << "sha256(''): " << riprap::sha256_hex("") << '\n'
      << "sha256('abc'): " << riprap::sha256_hex("abc") << '\n'
      << "sha256(448 bits): "
      << riprap::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")
      << '\n'
      << "sha256(1000 x 'a'): " << riprap::sha256_hex(std::string(1000, 'a')) << '\n';

  out << "json: " << riprap::json_string("a\"b\\c\nd\te") << ' '
      << riprap::json_number(std::nan("")) << ' ' << riprap::json_number(0.1) << ' '
      << riprap::json_object({{"x", "1"}, {"y", riprap::json_array({"2", "3"}, 2)}})
      << '\n';

  // Overrides replace the file's values; bad ones name the command line.
  {
    std::ofstream scene("scene.prm");
    scene << "subsection simulation\n  set end time = 1\nend\n";
  }
  const riprap::ParameterFile overridden(
    "scene.prm", declare_time, {"simulation/end time = 2.5", "simulation/max cfl=0.25"});
  {
    riprap::ScopedSubsection section(overridden.handler(), "simulation");
    out << "end time " << overridden.handler().get_double("end time") << ", max cfl "
        << overridden.handler().get_double("max cfl") << ", max cfl set "
        << overridden.is_set("simulation/max cfl") << ", start time set "
        << overridden.is_set("simulation/start time") << '\n';
  }
  try
    {
      overridden.fail("simulation/end time", "a check after parsing");
    }
  catch (const riprap::InputError &error)
    {
      out << error.what() << '\n';
    }
  for (const char *bad : {"simulation/end time",
                          "simulation/end tim = 2",
                          "simulation/max cfl = fast",
                          "nowhere/end time = 2"})
    try
      {
        riprap::ParameterFile refused("scene.prm", declare_time, {bad});
        out << "accepted " << bad << '\n';
      }
    catch (const riprap::InputError &error)
      {
        out << error.what() << '\n';
      }
}
