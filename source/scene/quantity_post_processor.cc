#include <riprap/core/parameter_file.h>
#include <riprap/scene/quantity_post_processor.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace riprap {
  namespace {
    std::map<std::string, PostProcessorRegistry::Entry> &registry()
    {
      static std::map<std::string, PostProcessorRegistry::Entry> entries;
      return entries;
    }

    // The window every post-processor takes.
    const std::map<std::string, double> window_options{
      {"after", -std::numeric_limits<double>::max()},
      {"until", std::numeric_limits<double>::max()}};
  } // namespace

  double PostProcessorArguments::option(const std::string &name) const
  {
    const auto found = options.find(name);
    if (found == options.end())
      throw std::logic_error("the post-processor has no option '" + name + "'");
    return found->second;
  }

  QuantityPostProcessor::QuantityPostProcessor(const PostProcessorArguments &arguments)
      : arguments(arguments)
  {}

  const std::string &QuantityPostProcessor::column() const
  {
    return arguments.column;
  }

  ColumnWindow QuantityPostProcessor::window(const CsvSeries &series) const
  {
    const double after  = arguments.option("after");
    const double until  = arguments.option("until");
    const auto  &times  = series.column("time");
    const auto  &values = series.column(arguments.column);
    ColumnWindow rows;
    for (unsigned int i = 0; i < times.size(); ++i)
      if (times[i] >= after && times[i] <= until)
        {
          rows.times.push_back(times[i]);
          rows.values.push_back(values[i]);
        }
    if (rows.values.empty())
      throw QuantityUndefined("no rows of " + arguments.column + " in the time window");
    return rows;
  }

  bool PostProcessorRegistry::add(const std::string &name, Entry entry)
  {
    return registry().emplace(name, std::move(entry)).second;
  }

  const std::map<std::string, PostProcessorRegistry::Entry>
    &PostProcessorRegistry::entries()
  {
    return registry();
  }

  std::string PostProcessorRegistry::documentation()
  {
    std::string text;
    for (const auto &[name, entry] : registry())
      {
        text += (text.empty() ? "" : "; ") + name + " (" + entry.description;
        for (const auto &[option, default_value] : entry.options)
          text +=
            ", option " + option +
            (std::isnan(default_value) ? " required"
                                       : " default " + format_number(default_value));
        text += ")";
      }
    return text;
  }

  std::unique_ptr<QuantityPostProcessor> PostProcessorRegistry::create(
    const std::string &text, const std::vector<std::string> &columns)
  {
    std::istringstream     in(text);
    std::string            name;
    PostProcessorArguments arguments;
    if (!(in >> name >> arguments.column))
      throw std::invalid_argument("'" + text +
                                  "' is not of the form '<post-processor> <column> "
                                  "[<option> <number>]...'");
    const auto entry = registry().find(name);
    if (entry == registry().end())
      {
        std::string names;
        for (const auto &known : registry())
          names += (names.empty() ? "" : ", ") + known.first;
        throw std::invalid_argument("there is no post-processor '" + name +
                                    "' (there are " + names + ")");
      }
    if (std::find(columns.begin(), columns.end(), arguments.column) == columns.end())
      throw std::invalid_argument("there is no CSV column " + arguments.column);

    arguments.options = window_options;
    arguments.options.insert(entry->second.options.begin(), entry->second.options.end());
    std::string option;
    while (in >> option)
      {
        double value;
        if (arguments.options.count(option) == 0)
          throw std::invalid_argument("the post-processor " + name + " has no option '" +
                                      option + "'");
        if (!(in >> value))
          throw std::invalid_argument("the option '" + option + "' needs a number");
        arguments.options[option] = value;
      }
    for (const auto &[option, value] : arguments.options)
      if (std::isnan(value))
        throw std::invalid_argument("the post-processor " + name + " needs the option '" +
                                    option + " <number>'");
    return entry->second.create(arguments);
  }
} // namespace riprap
