#pragma once

#include <riprap/core/input_error.h>

#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace riprap {
  /**
   * A parsed `.prm` file: deal.II's ParameterHandler plus the line on which each key
   * and subsection was written, so that checks made after parsing (inconsistent
   * settings, missing files) can still point the user to the line.
   *
   * Keys are addressed by their full path, subsections joined by '/', e.g.
   * "simulation/end time".
   */
  class ParameterFile
  {
  public:
    using Declarator = std::function<void(dealii::ParameterHandler &)>;

    /**
     * Read @p file_name. @p declare is called first with the subsection names that the
     * file opens (so that per-id subsections such as `boundary 3` can be declared for
     * exactly the ids the file uses). Then each of @p overrides, "path/key = value"
     * (the command line's `--set`), replaces the file's value. Throws InputError on
     * any problem.
     */
    ParameterFile(const std::string                                        &file_name,
                  const std::function<void(dealii::ParameterHandler &,
                                           const std::set<std::string> &)> &declare,
                  const std::vector<std::string> &overrides = {});

    /// Parse from a string instead of a file; @p name is used in messages.
    ParameterFile(const std::string                                        &name,
                  const std::string                                        &text,
                  const std::function<void(dealii::ParameterHandler &,
                                           const std::set<std::string> &)> &declare);

    /// The handler, to read values. Reading enters and leaves subsections but never
    /// changes a value, so a const file hands out a usable handler.
    dealii::ParameterHandler &handler() const;

    const std::string &file_name() const;

    /// Line of `set <key>` for a full key path, 0 when the file does not set it.
    unsigned int line_of(const std::string &key_path) const;

    /// Whether the file or an override sets the key (else its default holds).
    bool is_set(const std::string &key_path) const;

    /// The text that was parsed (the file as it was read).
    const std::string &text() const;

    /// The overrides as given, "path/key = value".
    const std::vector<std::string> &overrides() const;

    /**
     * The file that @p key_path names, its @p value relative to this file's folder
     * unless absolute; fails naming the key when the value is empty or no such file
     * exists. @p what names the kind of file in the message ("mesh file").
     */
    std::string file_beside(const std::string &key_path,
                            const std::string &value,
                            const std::string &what) const;

    /// Throw an InputError about @p key_path (a full path).
    [[noreturn]] void fail(const std::string &key_path, const std::string &message) const;

    /// Subsection paths (joined by '/') opened anywhere in the file.
    const std::set<std::string> &subsections() const;

  private:
    void parse(const std::string                                        &text,
               const std::function<void(dealii::ParameterHandler &,
                                        const std::set<std::string> &)> &declare);
    void apply_overrides();

    std::string                         name;
    std::string                         source_text;
    mutable dealii::ParameterHandler    prm;
    std::map<std::string, unsigned int> key_lines;
    std::set<std::string>               opened_subsections;
    std::vector<std::string>            override_texts;
    /// Full key path of each override, in the order given.
    std::vector<std::string> override_keys;
  };

  /**
   * Enter the subsections of @p path (joined by '/') on construction, leave them on
   * destruction, so that declarations and reads of one module stay balanced.
   */
  class ScopedSubsection
  {
  public:
    ScopedSubsection(dealii::ParameterHandler &prm, const std::string &path);
    ~ScopedSubsection();

  private:
    dealii::ParameterHandler &prm;
    unsigned int              depth;
  };

  /**
   * The names of the subsections `<prefix><name>` that @p opened holds directly, e.g.
   * with the prefix "particles/template " the template names; a documentation run
   * (nothing opened) gets one named "default".
   */
  std::vector<std::string> named_subsections(const std::set<std::string> &opened,
                                             const std::string           &prefix);

  /// @p text without the blanks around it.
  std::string trim(const std::string &text);

  /// Split "a, b, c" at @p separator and trim blanks around each piece.
  std::vector<std::string> split_list(const std::string &text, char separator);

  /// A number as a user would write it (shortest form, no trailing zeros).
  std::string format_number(double value);

  /// Parse a list of finite numbers, "0, 0.5, 1"; std::invalid_argument naming the
  /// first piece that is not one.
  std::vector<double> parse_numbers(const std::string &text);
} // namespace riprap
