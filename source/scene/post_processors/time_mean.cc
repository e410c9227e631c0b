#include <riprap/scene/quantity_post_processor.h>

namespace riprap {
  namespace {
    /// The mean over time (trapezoidal, so that the rows of short steps weigh less).
    class TimeMean : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        const auto rows = window(series);
        if (rows.values.size() == 1)
          return rows.values[0];
        double integral = 0;
        for (unsigned int i = 1; i < rows.values.size(); ++i)
          integral += 0.5 * (rows.values[i] + rows.values[i - 1]) *
                      (rows.times[i] - rows.times[i - 1]);
        const double span = rows.times.back() - rows.times.front();
        if (span <= 0)
          throw QuantityUndefined("the window of " + column() + " spans no time");
        return integral / span;
      }
    };

    const bool registered =
      register_post_processor<TimeMean>("mean", "the mean over the window's time");
  } // namespace
} // namespace riprap
