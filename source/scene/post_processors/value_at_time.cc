#include <riprap/core/parameter_file.h>
#include <riprap/scene/quantity_post_processor.h>

#include <algorithm>

namespace riprap {
  namespace {
    /// The value at a given time, linear between the rows around it: a surge front
    /// at 0.2 s, the kinetic energy at the end of a decay.
    class ValueAtTime : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        const auto   rows = window(series);
        const double time = arguments.option("time");
        if (time < rows.times.front() || time > rows.times.back())
          throw QuantityUndefined("the run's rows of " + column() +
                                  " do not reach t = " + format_number(time));
        const auto after = std::lower_bound(rows.times.begin(), rows.times.end(), time) -
                           rows.times.begin();
        if (rows.times[after] == time)
          return rows.values[after];
        const double weight =
          (time - rows.times[after - 1]) / (rows.times[after] - rows.times[after - 1]);
        return (1 - weight) * rows.values[after - 1] + weight * rows.values[after];
      }
    };

    const bool registered = register_post_processor<ValueAtTime>(
      "at",
      "the value at a time, interpolated linearly between rows",
      {{"time", required_option}});
  } // namespace
} // namespace riprap
