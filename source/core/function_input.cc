#include <riprap/core/function_input.h>

#include <iostream>
#include <map>
#include <sstream>

namespace riprap {
  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>> make_function(
    const std::string &expression, const unsigned int n_components)
  {
    const auto pieces = split_list(expression, ';');
    if (pieces.size() != n_components)
      throw std::invalid_argument("expected " + std::to_string(n_components) +
                                  " expression(s) separated by ';', found " +
                                  std::to_string(pieces.size()));
    const std::string variables = dim == 2 ? "x,y,t" : "x,y,z,t";
    auto function = std::make_unique<dealii::FunctionParser<dim>>(n_components);
    // deal.II prints muParser's diagnosis to std::cerr before it throws; the user gets
    // one message from riprap instead.
    std::ostringstream muted;
    std::streambuf    *cerr_buffer = std::cerr.rdbuf(muted.rdbuf());
    try
      {
        function->initialize(
          variables, pieces, std::map<std::string, double>{{"pi", M_PI}}, true);
        // muParser reports some errors (unknown variables) only on evaluation.
        dealii::Point<dim> origin;
        for (unsigned int c = 0; c < n_components; ++c)
          function->value(origin, c);
        std::cerr.rdbuf(cerr_buffer);
      }
    catch (const std::exception &)
      {
        std::cerr.rdbuf(cerr_buffer);
        throw std::invalid_argument("cannot parse the function '" + expression + "'");
      }
    return function;
  }

  template <int dim>
  std::unique_ptr<dealii::FunctionParser<dim>> make_function(
    const ParameterFile &file,
    const std::string   &key_path,
    const std::string   &expression,
    const unsigned int   n_components)
  {
    try
      {
        return make_function<dim>(expression, n_components);
      }
    catch (const std::invalid_argument &error)
      {
        file.fail(key_path, error.what());
      }
  }

  void check_function(const ParameterFile &file,
                      const std::string   &key_path,
                      const std::string   &expression,
                      const unsigned int   dim,
                      const unsigned int   n_components)
  {
    if (dim == 2)
      make_function<2>(file, key_path, expression, n_components);
    else
      make_function<3>(file, key_path, expression, n_components);
  }

  bool is_zero_function(const std::string &expression)
  {
    for (const auto &piece : split_list(expression, ';'))
      try
        {
          if (parse_numbers(piece) != std::vector<double>{0.0})
            return false;
        }
      catch (const std::invalid_argument &)
        {
          return false;
        }
    return true;
  }

  std::string vector_function_text(const ParameterFile &file,
                                   const std::string   &key_path,
                                   const std::string   &value,
                                   const unsigned int   dim)
  {
    const std::string text =
      file.is_set(key_path) ? value : (dim == 2 ? "0; 0" : "0; 0; 0");
    check_function(file, key_path, text, dim, dim);
    return text;
  }

  template std::unique_ptr<dealii::FunctionParser<2>> make_function<2>(
    const std::string &, unsigned int);
  template std::unique_ptr<dealii::FunctionParser<3>> make_function<3>(
    const std::string &, unsigned int);
  template std::unique_ptr<dealii::FunctionParser<2>> make_function<2>(
    const ParameterFile &, const std::string &, const std::string &, unsigned int);
  template std::unique_ptr<dealii::FunctionParser<3>> make_function<3>(
    const ParameterFile &, const std::string &, const std::string &, unsigned int);
} // namespace riprap
