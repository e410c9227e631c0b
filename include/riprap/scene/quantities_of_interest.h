#pragma once

#include <riprap/core/parameter_file.h>
#include <riprap/io/csv_series.h>
#include <riprap/scene/quantity_post_processor.h>

#include <memory>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace riprap {
  /// A quantity of interest or a check at the end of a run.
  struct QuantityResult
  {
    std::string name;
    /// Its post-processor as written, e.g. "max force_2_y after 10".
    std::string definition;
    /// Empty when the run gives no value; then @p undefined_reason says why.
    std::optional<double> value;
    std::string           undefined_reason;
    std::optional<double> reference;
    /// The accepted interval: reference -/+ tolerance, or a check's range.
    std::optional<double> low, high;

    /// |value - reference| / |reference| (the absolute error where the reference is 0).
    std::optional<double> relative_error() const;

    /// Whether the value lies in the accepted interval; true where there is none.
    bool accepted() const;

    /// Whether an interval is given, so that accepted() can fail.
    bool has_tolerance() const;
  };

  /**
   * The numbers a scene is run for, from `subsection quantities of interest`: named
   * quantities (`subsection quantity <name>`: a post-processor of the CSV time series,
   * an optional reference and tolerance) and the terse `checks` (a post-processor and
   * an accepted range) that the tests assert.
   */
  class QuantitiesOfInterest
  {
  public:
    /// @p opened: the subsections the file opens, for the `quantity <name>` ones.
    static void declare_parameters(dealii::ParameterHandler    &prm,
                                   const std::set<std::string> &opened);

    /// Read the quantities and checks; each must name one of @p columns.
    void parse_parameters(const ParameterFile            &file,
                          const std::vector<std::string> &columns);

    /// Every quantity, then every check, over the series as it stands.
    std::vector<QuantityResult> evaluate(const CsvSeries &series) const;

    /// Print one line per result; 0 if every result is accepted, 2 otherwise.
    static int report(const std::vector<QuantityResult> &results, std::ostream &out);

  private:
    struct Definition
    {
      QuantityResult                         limits;
      std::unique_ptr<QuantityPostProcessor> post_processor;
    };
    std::vector<Definition> definitions;
  };
} // namespace riprap
