#include <riprap/core/parameter_file.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace riprap {
  std::string trim(const std::string &text)
  {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos)
      return "";
    const auto last = text.find_last_not_of(" \t\r");
    return text.substr(first, last - first + 1);
  }

  namespace {
    // Collapse runs of blanks as ParameterHandler does when it matches names.
    std::string normalise_blanks(const std::string &text)
    {
      std::string result;
      bool        in_blank = false;
      for (const char c : trim(text))
        if (std::isspace(static_cast<unsigned char>(c)))
          in_blank = true;
        else
          {
            if (in_blank)
              result += ' ';
            result += c;
            in_blank = false;
          }
      return result;
    }

    std::string join(const std::vector<std::string> &path)
    {
      std::string result;
      for (const auto &name : path)
        result += (result.empty() ? "" : "/") + name;
      return result;
    }

    std::string join(const std::vector<std::string> &path, const std::string &last)
    {
      return path.empty() ? last : join(path) + "/" + last;
    }
  } // namespace

  InputError::InputError(const std::string &file,
                         const unsigned int line,
                         const std::string &key,
                         const std::string &message)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : "") +
                           (key.empty() ? "" : ": '" + key + "'") + ": " + message)
      , file(file)
      , line(line)
      , key(key)
      , message(message)
  {}

  namespace {
    // Where an override's value comes from, in messages.
    const std::string override_origin = "--set on the command line";
  } // namespace

  ParameterFile::ParameterFile(
    const std::string &file_name,
    const std::function<void(dealii::ParameterHandler &, const std::set<std::string> &)>
                                   &declare,
    const std::vector<std::string> &overrides)
      : name(file_name)
      , override_texts(overrides)
  {
    std::ifstream in(file_name);
    if (!in)
      throw InputError(file_name, 0, "", "cannot open the parameter file");
    std::stringstream text;
    text << in.rdbuf();
    parse(text.str(), declare);
  }

  ParameterFile::ParameterFile(
    const std::string &name,
    const std::string &text,
    const std::function<void(dealii::ParameterHandler &, const std::set<std::string> &)>
      &declare)
      : name(name)
  {
    parse(text, declare);
  }

  void ParameterFile::parse(
    const std::string &text,
    const std::function<void(dealii::ParameterHandler &, const std::set<std::string> &)>
      &declare)
  {
    source_text = text;
    // First pass: where each key and subsection is, so that later checks can name
    // the line. Syntax errors are left to ParameterHandler, which reports them.
    std::map<unsigned int, std::string> key_at_line;
    {
      std::istringstream       in(text);
      std::string              raw;
      std::vector<std::string> path;
      unsigned int             line_number = 0;
      while (std::getline(in, raw))
        {
          ++line_number;
          const std::string line = normalise_blanks(raw.substr(0, raw.find('#')));
          if (line.rfind("subsection ", 0) == 0)
            {
              path.push_back(normalise_blanks(line.substr(11)));
              opened_subsections.insert(join(path));
              key_at_line[line_number] = join(path);
            }
          else if (line == "end" && !path.empty())
            path.pop_back();
          else if (line.rfind("set ", 0) == 0 && line.find('=') != std::string::npos)
            {
              const std::string key =
                join(path, normalise_blanks(line.substr(4, line.find('=') - 4)));
              key_lines.emplace(key, line_number);
              key_at_line[line_number] = key;
            }
        }
    }

    for (const auto &text : override_texts)
      {
        const auto equals = text.find('=');
        if (equals == std::string::npos)
          throw InputError(override_origin,
                           0,
                           "",
                           "'" + text + "' is not of the form 'subsection/key = value'");
        const std::string key = normalise_blanks(text.substr(0, equals));
        override_keys.push_back(key);
        // An override may name a per-name subsection the file does not open.
        for (auto slash = key.find('/'); slash != std::string::npos;
             slash      = key.find('/', slash + 1))
          opened_subsections.insert(key.substr(0, slash));
      }

    declare(prm, opened_subsections);

    std::istringstream in(text);
    try
      {
        prm.parse_input(in, name, "", false);
      }
    catch (const dealii::ExceptionBase &exception)
      {
        std::ostringstream info;
        exception.print_info(info);
        std::string  message = normalise_blanks(info.str());
        unsigned int line    = 0;
        std::smatch  match;
        // deal.II writes "Line <N> of file <F>: ..." (one message omits the '>').
        static const std::regex where(R"(Line <(\d+)> of file <[^>:]*>?:?\s*)");
        if (std::regex_search(message, match, where))
          {
            line    = std::stoul(match[1]);
            message = match.prefix().str() + match.suffix().str();
          }
        const auto key = key_at_line.find(line);
        throw InputError(
          name, line, key == key_at_line.end() ? "" : key->second, trim(message));
      }
    apply_overrides();
  }

  void ParameterFile::apply_overrides()
  {
    for (unsigned int i = 0; i < override_keys.size(); ++i)
      {
        const std::string &key = override_keys[i];
        const std::string  value =
          trim(override_texts[i].substr(override_texts[i].find('=') + 1));
        const auto  last_slash = key.rfind('/');
        const auto &path =
          last_slash == std::string::npos ? std::string() : key.substr(0, last_slash);
        const ScopedSubsection section(prm, path);
        try
          {
            prm.set(last_slash == std::string::npos ? key : key.substr(last_slash + 1),
                    value);
          }
        catch (const dealii::ParameterHandler::ExcEntryUndeclared &)
          {
            fail(key, "there is no such key");
          }
        catch (const dealii::ExceptionBase &)
          {
            fail(key, "the value '" + value + "' does not match the key's pattern");
          }
      }
  }

  dealii::ParameterHandler &ParameterFile::handler() const
  {
    return prm;
  }

  const std::string &ParameterFile::file_name() const
  {
    return name;
  }

  unsigned int ParameterFile::line_of(const std::string &key_path) const
  {
    const auto entry = key_lines.find(key_path);
    return entry == key_lines.end() ? 0 : entry->second;
  }

  bool ParameterFile::is_set(const std::string &key_path) const
  {
    return key_lines.count(key_path) > 0 ||
           std::find(override_keys.begin(), override_keys.end(), key_path) !=
             override_keys.end();
  }

  const std::string &ParameterFile::text() const
  {
    return source_text;
  }

  const std::vector<std::string> &ParameterFile::overrides() const
  {
    return override_texts;
  }

  std::string ParameterFile::file_beside(const std::string &key_path,
                                         const std::string &value,
                                         const std::string &what) const
  {
    if (value.empty())
      fail(key_path, "no " + what + " given");
    std::filesystem::path path = value;
    if (path.is_relative())
      path = std::filesystem::path(file_name()).parent_path() / path;
    if (!std::filesystem::is_regular_file(path))
      fail(key_path, "the " + what + " " + path.string() + " does not exist");
    return path.string();
  }

  void ParameterFile::fail(const std::string &key_path, const std::string &message) const
  {
    if (std::find(override_keys.begin(), override_keys.end(), key_path) !=
        override_keys.end())
      throw InputError(override_origin, 0, key_path, message);
    throw InputError(name, line_of(key_path), key_path, message);
  }

  const std::set<std::string> &ParameterFile::subsections() const
  {
    return opened_subsections;
  }

  ScopedSubsection::ScopedSubsection(dealii::ParameterHandler &prm,
                                     const std::string        &path)
      : prm(prm)
      , depth(0)
  {
    for (const auto &name : split_list(path, '/'))
      {
        prm.enter_subsection(name);
        ++depth;
      }
  }

  ScopedSubsection::~ScopedSubsection()
  {
    for (unsigned int i = 0; i < depth; ++i)
      prm.leave_subsection();
  }

  std::vector<std::string> named_subsections(const std::set<std::string> &opened,
                                             const std::string           &prefix)
  {
    std::vector<std::string> names;
    for (const auto &path : opened)
      if (path.rfind(prefix, 0) == 0 &&
          path.find('/', prefix.size()) == std::string::npos)
        names.push_back(path.substr(prefix.size()));
    if (names.empty() && opened.empty())
      names.push_back("default");
    return names;
  }

  std::vector<std::string> split_list(const std::string &text, const char separator)
  {
    std::vector<std::string> pieces;
    std::string              piece;
    std::istringstream       in(text);
    while (std::getline(in, piece, separator))
      pieces.push_back(trim(piece));
    if (!text.empty() && text.back() == separator)
      pieces.emplace_back();
    if (pieces.size() == 1 && pieces[0].empty())
      pieces.clear();
    return pieces;
  }

  std::string format_number(const double value)
  {
    std::ostringstream out;
    out << value;
    return out.str();
  }

  std::vector<double> parse_numbers(const std::string &text)
  {
    std::vector<double> numbers;
    for (const auto &piece : split_list(text, ','))
      {
        std::size_t used = 0;
        double      value;
        try
          {
            value = std::stod(piece, &used);
          }
        catch (const std::exception &)
          {
            throw std::invalid_argument("'" + piece + "' is not a number");
          }
        // nan and inf parse, but no input means them.
        if (used != piece.size() || !std::isfinite(value))
          throw std::invalid_argument("'" + piece + "' is not a number");
        numbers.push_back(value);
      }
    return numbers;
  }
} // namespace riprap
