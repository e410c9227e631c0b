#include <riprap/core/parameter_file.h>
#include <riprap/scene/quantity_post_processor.h>

#include <algorithm>
#include <cmath>

namespace riprap {
  namespace {
    /**
     * The value a signal settles to: its mean over the last `span` seconds of the
     * window, undefined where it still moves there by more than `tolerance` of that
     * mean (a settling velocity that has not settled is no settling velocity).
     */
    class SteadyValue : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        const auto   rows  = window(series);
        const double start = rows.times.back() - arguments.option("span");
        if (start < rows.times.front())
          throw QuantityUndefined("the window of " + column() +
                                  " is shorter than the span");
        double       sum = 0, low = rows.values.back(), high = rows.values.back();
        unsigned int count = 0;
        for (unsigned int i = 0; i < rows.values.size(); ++i)
          if (rows.times[i] >= start)
            {
              sum += rows.values[i];
              low  = std::min(low, rows.values[i]);
              high = std::max(high, rows.values[i]);
              ++count;
            }
        const double mean = sum / count;
        if (high - low > arguments.option("tolerance") * std::abs(mean))
          throw QuantityUndefined(column() + " is not steady: it varies by " +
                                  format_number((high - low) / std::abs(mean)) +
                                  " of its mean over the last span");
        return mean;
      }
    };

    const bool registered = register_post_processor<SteadyValue>(
      "steady",
      "the mean over the last span seconds, undefined if it varies there by more than "
      "tolerance of the mean",
      {{"span", required_option}, {"tolerance", 0.01}});
  } // namespace
} // namespace riprap
