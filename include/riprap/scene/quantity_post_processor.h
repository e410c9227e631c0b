#pragma once

#include <riprap/io/csv_series.h>

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace riprap {
  /// A quantity the run gives no value for (a signal that never oscillates, a
  /// settling velocity that never settles); the message says why.
  class QuantityUndefined : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * What a post-processor is written as: "<post-processor> <column> [<option>
   * <number>]...", e.g. "max force_2_y after 10" or "at water_front time 0.2". Every
   * post-processor takes the options `after` and `until`, the time window of rows it
   * reduces (the whole run by default).
   */
  struct PostProcessorArguments
  {
    std::string                   column;
    std::map<std::string, double> options;

    /// A given option, or the declared default.
    double option(const std::string &name) const;
  };

  /// The rows of one CSV column whose time lies in a window.
  struct ColumnWindow
  {
    std::vector<double> times;
    std::vector<double> values;
  };

  /**
   * One number computed from the run's CSV time series: the base of the
   * post-processors that quantities of interest name. A new post-processor is one
   * file in source/scene/post_processors/ that derives from this class and registers
   * it with register_post_processor().
   */
  class QuantityPostProcessor
  {
  public:
    explicit QuantityPostProcessor(const PostProcessorArguments &arguments);
    virtual ~QuantityPostProcessor() = default;

    /// The value; throws QuantityUndefined when the run gives none.
    virtual double evaluate(const CsvSeries &series) const = 0;

    const std::string &column() const;

  protected:
    /// The column's rows in [after, until]; throws QuantityUndefined when none.
    ColumnWindow window(const CsvSeries &series) const;

    const PostProcessorArguments arguments;
  };

  /**
   * The post-processors by name, filled when the library loads: each file of
   * source/scene/post_processors/ adds its own.
   */
  class PostProcessorRegistry
  {
  public:
    using Factory = std::function<std::unique_ptr<QuantityPostProcessor>(
      const PostProcessorArguments &)>;

    struct Entry
    {
      /// One line for the parameter documentation.
      std::string description;
      /// Options besides `after` and `until`, with their defaults (NaN: required).
      std::map<std::string, double> options;
      Factory                       create;
    };

    static bool add(const std::string &name, Entry entry);

    static const std::map<std::string, Entry> &entries();

    /// The registered names with their options, for the parameter documentation.
    static std::string documentation();

    /**
     * Parse "<post-processor> <column> [<option> <number>]..." and create it; throws
     * std::invalid_argument naming what is wrong. The column must be one of
     * @p columns.
     */
    static std::unique_ptr<QuantityPostProcessor> create(
      const std::string &text, const std::vector<std::string> &columns);
  };

  /// What a post-processor's file calls, at static initialisation, to add it.
  template <class PostProcessor>
  bool register_post_processor(const std::string                   &name,
                               const std::string                   &description,
                               const std::map<std::string, double> &options = {})
  {
    return PostProcessorRegistry::add(
      name, {description, options, [](const PostProcessorArguments &arguments) {
               return std::make_unique<PostProcessor>(arguments);
             }});
  }

  /// The value a required option is declared with.
  constexpr double required_option = std::numeric_limits<double>::quiet_NaN();
} // namespace riprap
