#include <riprap/scene/quantity_post_processor.h>

#include <algorithm>
#include <numeric>

namespace riprap {
  namespace {
    // The times at which a signal crosses its mean upwards, interpolated linearly.
    std::vector<double> upward_crossings(const ColumnWindow &rows)
    {
      const double mean =
        std::accumulate(rows.values.begin(), rows.values.end(), 0.0) / rows.values.size();
      std::vector<double> crossings;
      for (unsigned int i = 1; i < rows.values.size(); ++i)
        if (rows.values[i - 1] < mean && rows.values[i] >= mean)
          crossings.push_back(rows.times[i - 1] +
                              (rows.times[i] - rows.times[i - 1]) *
                                (mean - rows.values[i - 1]) /
                                (rows.values[i] - rows.values[i - 1]));
      return crossings;
    }

    // Whole periods between the first and the last upward crossing, per time.
    double frequency(const ColumnWindow &rows, const std::string &column)
    {
      const auto crossings = upward_crossings(rows);
      if (crossings.size() < 2)
        throw QuantityUndefined(column +
                                " does not oscillate about its mean in the window");
      return (crossings.size() - 1) / (crossings.back() - crossings.front());
    }

    /// The frequency of the oscillation about the window's mean.
    class Frequency : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        return frequency(window(series), column());
      }
    };

    /// The Strouhal number f L / U of that oscillation.
    class StrouhalNumber : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        return frequency(window(series), column()) * arguments.option("length") /
               arguments.option("speed");
      }
    };

    /// Half the difference of the largest and the smallest value: the amplitude of
    /// an oscillation about a mean that is not zero.
    class Amplitude : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        const auto rows = window(series);
        const auto [low, high] =
          std::minmax_element(rows.values.begin(), rows.values.end());
        return 0.5 * (*high - *low);
      }
    };

    const bool registered =
      register_post_processor<Frequency>(
        "frequency",
        "the frequency of the oscillation about the window's mean, from its upward "
        "crossings") &&
      register_post_processor<StrouhalNumber>(
        "strouhal",
        "that frequency times length / speed",
        {{"length", required_option}, {"speed", required_option}}) &&
      register_post_processor<Amplitude>("amplitude",
                                         "half of the largest minus the smallest value");
  } // namespace
} // namespace riprap
