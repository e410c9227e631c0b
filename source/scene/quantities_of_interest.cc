#include <riprap/scene/quantities_of_interest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace riprap {
  namespace {
    const std::string section        = "quantities of interest";
    const std::string quantity_label = "quantity ";

    // The names of the `quantity <name>` subsections a file opens.
    std::vector<std::string> quantity_names(const std::set<std::string> &opened)
    {
      return named_subsections(opened, section + "/" + quantity_label);
    }

    // Those names in the order of the file's lines.
    std::vector<std::string> quantity_names(const ParameterFile &file)
    {
      auto       names = quantity_names(file.subsections());
      const auto line  = [&](const std::string &name) {
        return file.line_of(section + "/" + quantity_label + name + "/value");
      };
      std::stable_sort(names.begin(), names.end(), [&](const auto &a, const auto &b) {
        return line(a) < line(b);
      });
      return names;
    }

    std::optional<double> optional_number(const ParameterFile &file,
                                          const std::string   &key_path,
                                          const std::string   &text)
    {
      if (text.empty())
        return std::nullopt;
      try
        {
          const auto numbers = parse_numbers(text);
          if (numbers.size() == 1)
            return numbers[0];
        }
      catch (const std::invalid_argument &)
        {}
      file.fail(key_path, "'" + text + "' is not a number");
    }
  } // namespace

  std::optional<double> QuantityResult::relative_error() const
  {
    if (!value || !reference)
      return std::nullopt;
    const double error = std::abs(*value - *reference);
    return *reference == 0 ? error : error / std::abs(*reference);
  }

  bool QuantityResult::has_tolerance() const
  {
    return low.has_value();
  }

  bool QuantityResult::accepted() const
  {
    if (!has_tolerance())
      return true;
    return value && *value >= *low && *value <= *high;
  }

  void QuantitiesOfInterest::declare_parameters(dealii::ParameterHandler    &prm,
                                                const std::set<std::string> &opened)
  {
    using namespace dealii::Patterns;
    ScopedSubsection quantities(prm, section);
    prm.declare_entry(
      "checks",
      "",
      Anything(),
      "Acceptance ranges checked at the end, '<post-processor> <csv column> <low> "
      "<high> [<option> <number>]...' separated by ';' (the post-processors as for a "
      "quantity's value); a failed check gives exit code 2.");

    for (const auto &name : quantity_names(opened))
      {
        ScopedSubsection quantity(prm, quantity_label + name);
        prm.declare_entry(
          "value",
          "",
          Anything(),
          "How the quantity comes from the CSV time series: '<post-processor> <csv "
          "column> [<option> <number>]...'; every post-processor takes the options "
          "after and until (the time window of rows it reduces). Post-processors: " +
            PostProcessorRegistry::documentation() + ".");
        prm.declare_entry("reference",
                          "",
                          Anything(),
                          "The value the quantity should have (empty: none); the run "
                          "summary gives the relative error against it.");
        prm.declare_entry("tolerance",
                          "",
                          Anything(),
                          "Accepted absolute deviation from the reference (empty: "
                          "none); a quantity outside it gives exit code 2.");
        prm.declare_entry("relative tolerance",
                          "",
                          Anything(),
                          "Accepted deviation as a fraction of |reference| (empty: "
                          "none), instead of the tolerance.");
      }
  }

  void QuantitiesOfInterest::parse_parameters(const ParameterFile            &file,
                                              const std::vector<std::string> &columns)
  {
    auto &prm = file.handler();
    definitions.clear();
    for (const auto &name : quantity_names(file))
      {
        const std::string path = section + "/" + quantity_label + name;
        ScopedSubsection  quantity(prm, path);
        Definition        definition;
        definition.limits.name       = name;
        definition.limits.definition = prm.get("value");
        if (definition.limits.definition.empty())
          file.fail(path + "/value", "the quantity needs a value");
        try
          {
            definition.post_processor =
              PostProcessorRegistry::create(definition.limits.definition, columns);
          }
        catch (const std::invalid_argument &error)
          {
            file.fail(path + "/value", error.what());
          }
        definition.limits.reference =
          optional_number(file, path + "/reference", prm.get("reference"));
        const auto tolerance =
          optional_number(file, path + "/tolerance", prm.get("tolerance"));
        const auto relative = optional_number(
          file, path + "/relative tolerance", prm.get("relative tolerance"));
        if (tolerance && relative)
          file.fail(path + "/relative tolerance",
                    "give the tolerance or the relative tolerance, not both");
        if ((tolerance || relative) && !definition.limits.reference)
          file.fail(path + (tolerance ? "/tolerance" : "/relative tolerance"),
                    "a tolerance needs a reference");
        if ((tolerance && *tolerance < 0) || (relative && *relative < 0))
          file.fail(path + (tolerance ? "/tolerance" : "/relative tolerance"),
                    "a tolerance cannot be negative");
        if (tolerance || relative)
          {
            const double reference = *definition.limits.reference;
            const double width = tolerance ? *tolerance : *relative * std::abs(reference);
            definition.limits.low  = reference - width;
            definition.limits.high = reference + width;
          }
        definitions.push_back(std::move(definition));
      }

    std::string all_checks;
    {
      ScopedSubsection quantities(prm, section);
      all_checks = prm.get("checks");
    }
    for (const auto &text : split_list(all_checks, ';'))
      {
        std::istringstream in(text);
        std::string        name, column, option;
        double             low, high;
        if (!(in >> name >> column >> low >> high))
          file.fail(section + "/checks",
                    "'" + text +
                      "' is not of the form '<post-processor> <column> <low> <high> "
                      "[<option> <number>]...'");
        std::string options;
        std::getline(in, options);
        Definition definition;
        definition.limits.definition = name + " " + column + options;
        definition.limits.name       = "check " + definition.limits.definition;
        definition.limits.low        = low;
        definition.limits.high       = high;
        try
          {
            definition.post_processor =
              PostProcessorRegistry::create(definition.limits.definition, columns);
          }
        catch (const std::invalid_argument &error)
          {
            file.fail(section + "/checks", "'" + text + "': " + error.what());
          }
        definitions.push_back(std::move(definition));
      }
  }

  std::vector<QuantityResult> QuantitiesOfInterest::evaluate(
    const CsvSeries &series) const
  {
    std::vector<QuantityResult> results;
    for (const auto &definition : definitions)
      {
        QuantityResult result = definition.limits;
        try
          {
            result.value = definition.post_processor->evaluate(series);
          }
        catch (const QuantityUndefined &reason)
          {
            result.undefined_reason = reason.what();
          }
        results.push_back(result);
      }
    return results;
  }

  int QuantitiesOfInterest::report(const std::vector<QuantityResult> &results,
                                   std::ostream                      &out)
  {
    int exit_code = 0;
    for (const auto &result : results)
      {
        out << result.name;
        if (result.name.rfind("check ", 0) != 0)
          out << " (" << result.definition << ")";
        out << " = ";
        if (result.value)
          out << std::setprecision(6) << *result.value;
        else
          out << "undefined: " << result.undefined_reason;
        if (result.reference)
          out << ", reference " << *result.reference;
        if (const auto error = result.relative_error(); error && *result.reference != 0)
          out << ", error " << std::setprecision(3) << 100 * *error << " %";
        if (result.has_tolerance())
          out << std::setprecision(6) << " in [" << *result.low << ", " << *result.high
              << "]: " << (result.accepted() ? "ok" : "FAILED");
        out << "\n";
        if (!result.accepted())
          exit_code = 2;
      }
    return exit_code;
  }
} // namespace riprap
