#include <riprap/io/json_text.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace riprap {
  std::string json_string(const std::string &text)
  {
    std::string quoted = "\"";
    for (const char c : text)
      switch (c)
        {
          case '"':
            quoted += "\\\"";
            break;
          case '\\':
            quoted += "\\\\";
            break;
          case '\n':
            quoted += "\\n";
            break;
          case '\t':
            quoted += "\\t";
            break;
          default:
            if (static_cast<unsigned char>(c) < 0x20)
              {
                char escaped[8];
                std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
                quoted += escaped;
              }
            else
              quoted += c;
        }
    return quoted + "\"";
  }

  std::string json_number(const double value)
  {
    if (!std::isfinite(value))
      return "null";
    std::ostringstream out;
    out.precision(12);
    out << value;
    return out.str();
  }

  namespace {
    // Elements one per line between the brackets, each indented one level deeper.
    std::string bracketed(const std::vector<std::string> &elements,
                          const char                      open,
                          const char                      close,
                          const unsigned int              indent)
    {
      if (elements.empty())
        return std::string(1, open) + close;
      const std::string inner(indent + 2, ' ');
      std::string       text(1, open);
      for (unsigned int i = 0; i < elements.size(); ++i)
        text += (i ? ",\n" : "\n") + inner + elements[i];
      return text + "\n" + std::string(indent, ' ') + close;
    }
  } // namespace

  std::string json_object(const std::vector<std::pair<std::string, std::string>> &members,
                          const unsigned int                                      indent)
  {
    std::vector<std::string> elements;
    for (const auto &[key, value] : members)
      elements.push_back(json_string(key) + ": " + value);
    return bracketed(elements, '{', '}', indent);
  }

  std::string json_array(const std::vector<std::string> &elements,
                         const unsigned int              indent)
  {
    return bracketed(elements, '[', ']', indent);
  }
} // namespace riprap
