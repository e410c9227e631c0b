#include <riprap/scene/quantity_post_processor.h>

namespace riprap {
  namespace {
    /// The last row's value: a steady drag, an error at the end time.
    class FinalValue : public QuantityPostProcessor
    {
    public:
      using QuantityPostProcessor::QuantityPostProcessor;

      double evaluate(const CsvSeries &series) const override
      {
        return window(series).values.back();
      }
    };

    const bool registered =
      register_post_processor<FinalValue>("final", "the value of the window's last row");
  } // namespace
} // namespace riprap
