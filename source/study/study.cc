#include <riprap/core/sha256.h>
#include <riprap/study/child_process.h>
#include <riprap/study/study.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace riprap {
  namespace {
    const std::string sweep_label = "sweep ";
    // The parameter of a sweep that picks the scene file instead of a key.
    const std::string scene_parameter = "scene";

    std::vector<std::string> sweep_names(const std::set<std::string> &opened)
    {
      return named_subsections(opened, sweep_label);
    }

    std::string file_text(const std::string &name)
    {
      std::ifstream      in(name, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      return text.str();
    }

    // A label as a piece of a folder name.
    std::string folder_safe(const std::string &text)
    {
      std::string safe;
      for (const char c : text)
        safe +=
          std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '-';
      return safe;
    }

    std::string csv_cell(const std::string &text)
    {
      if (text.find_first_of(",\"\n") == std::string::npos)
        return text;
      std::string quoted = "\"";
      for (const char c : text)
        quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      return quoted + "\"";
    }

    std::string csv_number(const std::optional<double> &value)
    {
      if (!value || !std::isfinite(*value))
        return "";
      std::ostringstream out;
      out << std::setprecision(10) << *value;
      return out.str();
    }

    std::optional<double> number_at(const boost::property_tree::ptree &tree,
                                    const std::string                 &path)
    {
      const auto text =
        tree.get_optional<std::string>(boost::property_tree::ptree::path_type(path, '|'));
      if (!text || *text == "null" || text->empty())
        return std::nullopt;
      return std::stod(*text);
    }

    // The sweep names a setting refers to as '{<sweep>}'.
    std::vector<std::string> placeholder_names(const std::string &setting)
    {
      std::vector<std::string> names;
      for (auto open = setting.find('{'); open != std::string::npos;
           open      = setting.find('{', open + 1))
        {
               const auto close = setting.find('}', open);
               if (close == std::string::npos)
            break;
          names.push_back(setting.substr(open + 1, close - open - 1));
        }
      return names;
    }

    std::string last_line(const std::string &file_name)
    {
      std::ifstream in(file_name);
      std::string   line, last;
      while (std::getline(in, line))
        if (!line.empty())
          last = line;
      return last;
    }
  } // namespace

  void declare_study_parameters(dealii::ParameterHandler    &prm,
                                const std::set<std::string> &opened)
  {
    using namespace dealii::Patterns;
    prm.declare_entry("scene",
                      "",
                      Anything(),
                      "The base scene file (relative paths start at the study file's "
                      "folder); a sweep with parameter 'scene' replaces it.");
    prm.declare_entry("output directory",
                      "study",
                      Anything(),
                      "Folder of study.csv, study.png and runs/<run>/ (the output "
                      "folder of each run).");
    prm.declare_entry("ranks",
                      "1",
                      Integer(1),
                      "MPI ranks of each run; the runs go one after the other.");
    prm.declare_entry("launcher",
                      "mpirun -np {ranks}",
                      Anything(),
                      "The command that starts a run on more than one rank, words "
                      "separated by blanks, {ranks} replaced by the rank count.");
    prm.declare_entry("settings",
                      "",
                      Anything(),
                      "Overrides of every run, 'subsection/key = value' separated by "
                      "';', e.g. to write no fields.");
    prm.declare_entry("time limit per run",
                      "0",
                      Double(0),
                      "Stop a run after this much wall time [s] and record it as failed "
                      "(0: no limit).");

    for (const auto &name : sweep_names(opened))
      {
        ScopedSubsection sweep(prm, sweep_label + name);
        prm.declare_entry("parameter",
                          "",
                          Anything(),
                          "The key the values are given to, 'subsection/key' (or "
                          "'scene' for the scene file); empty with variants.");
        prm.declare_entry(
          "values", "", Anything(), "The values of the parameter, separated by ','.");
        prm.declare_entry(
          "variants",
          "",
          Anything(),
          "Instead of parameter and values: named sets of overrides, "
          "'<label>: key = value; key = value' separated by '|'; '{<sweep>}' in a "
          "value stands for that sweep's value in the same run.");
        prm.declare_entry("refinement",
                          "false",
                          Bool(),
                          "Whether the sweep refines the mesh from one value to the "
                          "next, so that the table gives observed convergence orders "
                          "(from the mean DoF counts).");
      }
  }

  Study::Study(const ParameterFile &file, const std::string &executable)
      : file(file)
      , executable(executable)
      , folder(std::filesystem::absolute(file.file_name()).parent_path().string())
  {
    auto &prm        = file.handler();
    base_scene       = prm.get("scene");
    output_directory = std::filesystem::absolute(prm.get("output directory")).string();
    ranks            = prm.get_integer("ranks");
    launcher         = prm.get("launcher");
    time_limit       = prm.get_double("time limit per run");
    for (const auto &setting : split_list(prm.get("settings"), ';'))
      {
        if (setting.find('=') == std::string::npos)
          file.fail("settings", "'" + setting + "' is not of the form 'key = value'");
        common_settings.push_back(setting);
      }
    parse_sweeps();
    if (sweeps.empty())
      file.fail("", "the study has no 'subsection sweep <name>'");
    // Every run's scene must exist before the first starts.
    members = make_members();
  }

  void Study::parse_sweeps()
  {
    auto &prm = file.handler();
    for (const auto &name : sweep_names(file.subsections()))
      {
        const std::string path = sweep_label + name;
        ScopedSubsection  section(prm, path);
        Sweep             sweep;
        sweep.name                  = name;
        sweep.refinement            = prm.get_bool("refinement");
        const std::string parameter = prm.get("parameter");
        const auto        values    = split_list(prm.get("values"), ',');
        const auto        variants  = split_list(prm.get("variants"), '|');
        sweep.placeholder           = parameter.empty() && variants.empty();
        if (values.empty() == variants.empty())
          file.fail(path + "/values", "a sweep needs values or variants, not both");
        if (!variants.empty() && !parameter.empty())
          file.fail(path + "/parameter",
                    "variants name their keys themselves: leave the parameter empty");
        for (const auto &value : values)
          {
            sweep.labels.push_back(value);
            sweep.settings.push_back(
              parameter.empty() ? std::vector<std::string>()
                                : std::vector<std::string>{parameter + " = " + value});
          }
        for (const auto &variant : variants)
          {
            const auto colon = variant.find(':');
            if (colon == std::string::npos || colon == 0)
              file.fail(path + "/variants",
                        "'" + variant +
                          "' is not of the form '<label>: key = value; ...'");
            sweep.labels.push_back(trim(variant.substr(0, colon)));
            std::vector<std::string> settings;
            for (const auto &setting : split_list(variant.substr(colon + 1), ';'))
              {
                if (setting.find('=') == std::string::npos)
                  file.fail(path + "/variants",
                            "'" + setting + "' is not of the form 'key = value'");
                settings.push_back(setting);
              }
            sweep.settings.push_back(settings);
          }
        sweeps.push_back(sweep);
      }
    // In the file's order: the first sweep varies slowest.
    const auto first_line = [this](const Sweep &sweep) {
      unsigned int line = std::numeric_limits<unsigned int>::max();
      for (const char *key : {"parameter", "values", "variants", "refinement"})
        if (const auto at = file.line_of(sweep_label + sweep.name + "/" + key); at > 0)
          line = std::min(line, at);
      return line;
    };
    std::stable_sort(sweeps.begin(), sweeps.end(), [&](const Sweep &a, const Sweep &b) {
      return first_line(a) < first_line(b);
    });

    unsigned int          refinement_sweeps = 0;
    std::set<std::string> referenced;
    for (const auto &sweep : sweeps)
      {
        refinement_sweeps += sweep.refinement;
        for (const auto &settings : sweep.settings)
          for (const auto &setting : settings)
            for (const auto &name : placeholder_names(setting))
              {
                if (std::none_of(sweeps.begin(), sweeps.end(), [&](const Sweep &other) {
                      return other.name == name;
                    }))
                  file.fail(sweep_label + sweep.name + "/variants",
                            "'{" + name + "}' names no sweep");
                referenced.insert(name);
              }
      }
    for (const auto &sweep : sweeps)
      if (sweep.placeholder && referenced.count(sweep.name) == 0)
        file.fail(sweep_label + sweep.name + "/parameter",
                  "values without a parameter must be used as {" + sweep.name +
                    "} in another sweep's variants");
    if (refinement_sweeps > 1)
      file.fail("", "at most one sweep can be the refinement");
  }

  std::vector<Study::Member> Study::make_members() const
  {
    std::vector<Member>       all;
    std::vector<unsigned int> choice(sweeps.size(), 0);
    while (true)
      {
        Member member;
        member.choice    = choice;
        member.scene     = base_scene;
        member.overrides = common_settings;
        for (unsigned int s = 0; s < sweeps.size(); ++s)
          {
            const auto &label = sweeps[s].labels[choice[s]];
            member.id +=
              (s ? "_" : "") + folder_safe(sweeps[s].name) + "-" + folder_safe(label);
            for (std::string setting : sweeps[s].settings[choice[s]])
              {
                for (unsigned int other = 0; other < sweeps.size(); ++other)
                  {
                    const std::string mark = "{" + sweeps[other].name + "}";
                    for (auto at = setting.find(mark); at != std::string::npos;
                         at      = setting.find(mark))
                      setting.replace(
                        at, mark.size(), sweeps[other].labels[choice[other]]);
                  }
                const auto equals = setting.find('=');
                if (trim(setting.substr(0, equals)) == scene_parameter)
                  member.scene = trim(setting.substr(equals + 1));
                else
                  member.overrides.push_back(setting);
              }
          }
        if (member.scene.empty())
          file.fail("scene", "the study needs a scene (or a sweep of the scene)");
        member.scene =
          std::filesystem::absolute(std::filesystem::path(folder) / member.scene)
            .lexically_normal()
            .string();
        if (!std::filesystem::is_regular_file(member.scene))
          file.fail("scene", "there is no scene file " + member.scene);
        member.directory = output_directory + "/runs/" + member.id;
        member.status    = "pending";
        member.overrides.push_back("output/directory = " + member.directory);
        all.push_back(member);

        // The next combination, the last sweep fastest.
        int s = static_cast<int>(sweeps.size()) - 1;
        for (; s >= 0; --s)
          if (++choice[s] < sweeps[s].labels.size())
            break;
          else
            choice[s] = 0;
        if (s < 0)
          return all;
      }
  }

  bool Study::read_summary(Member &member, const bool only_if_current) const
  {
    const std::string name = member.directory + "/summary.json";
    if (!std::filesystem::exists(name))
      return false;
    boost::property_tree::ptree summary;
    try
      {
        boost::property_tree::read_json(name, summary);
      }
    catch (const boost::property_tree::json_parser_error &)
      {
        return false;
      }
    const std::string status = summary.get<std::string>("status", "");
    if (only_if_current)
      {
        std::vector<std::string> overrides;
        for (const auto &entry : summary.get_child("overrides"))
          overrides.push_back(entry.second.get_value<std::string>());
        if ((status != "finished" && status != "outside tolerance") ||
            overrides != member.overrides ||
            summary.get<std::string>("scene", "") != member.scene ||
            summary.get<std::string>("scene sha256", "") !=
              sha256_hex(file_text(member.scene)))
          return false;
      }
    member.status  = status;
    member.message = summary.get<std::string>("message", "");
    for (const auto &[figure, path] : std::vector<std::pair<std::string, std::string>>{
           {"steps", "steps"},
           {"cells_mean", "cells|mean"},
           {"cells_max", "cells|max"},
           {"dofs_mean", "dofs|mean"},
           {"dofs_max", "dofs|max"},
           {"dimension", "dimension"},
           {"wall_time", "wall time"},
           {"core_seconds", "core seconds"}})
      if (const auto value = number_at(summary, path))
        member.figures[figure] = *value;
    double peak = 0;
    for (const auto &rank : summary.get_child("peak memory per rank MiB"))
      peak = std::max(peak, rank.second.get_value<double>());
    member.figures["peak_memory_mib"] = peak;

    for (const auto &entry : summary.get_child("quantities of interest"))
      {
        const auto &result = entry.second;
        Quantity    quantity;
        quantity.value     = number_at(result, "value");
        quantity.reference = number_at(result, "reference");
        quantity.error     = number_at(result, "relative error");
        const auto low     = number_at(result, "accepted low");
        const auto high    = number_at(result, "accepted high");
        if (low && high && quantity.reference)
          quantity.tolerance =
            0.5 * (*high - *low) /
            (*quantity.reference == 0 ? 1 : std::abs(*quantity.reference));
        const auto within = result.get<std::string>("within tolerance", "null");
        if (within != "null")
          quantity.within_tolerance = within == "true";
        member.quantities[result.get<std::string>("name")] = quantity;
      }
    return true;
  }

  void Study::run_member(Member            &member,
                         const unsigned int number,
                         const unsigned int count)
  {
    std::cout << "[" << number << "/" << count << "] " << member.id << ": " << std::flush;
    if (read_summary(member, true))
      {
        member.reused = true;
        std::cout << member.status << " (done before)\n";
        return;
      }
    std::filesystem::create_directories(member.directory);
    std::filesystem::remove(member.directory + "/summary.json");
    std::vector<std::string> arguments;
    if (ranks > 1)
      for (auto word : split_list(launcher, ' '))
        if (!word.empty())
          {
            if (const auto at = word.find("{ranks}"); at != std::string::npos)
              word.replace(at, 7, std::to_string(ranks));
            arguments.push_back(word);
          }
    arguments.insert(arguments.end(), {executable, member.scene});
    for (const auto &setting : member.overrides)
      arguments.insert(arguments.end(), {"--set", setting});

    const std::string log = member.directory + "/log";
    ChildExit         exit;
    try
      {
        exit = run_child_process(arguments, log, time_limit);
      }
    catch (const std::runtime_error &error)
      {
        member.status  = "failed";
        member.message = error.what();
        std::cout << "failed: " << member.message << "\n";
        return;
      }
    member.exit_status = exit.signal ? -exit.signal : exit.status;
    const bool summary = read_summary(member, false);
    if (exit.timed_out)
      {
        member.status = "failed";
        member.message =
          "stopped at the time limit of " + format_number(time_limit) + " s";
      }
    else if (!summary || member.status == "stopped")
      {
        member.status  = "failed";
        member.message = (exit.signal ? "killed by signal " + std::to_string(exit.signal)
                                      : "exit status " + std::to_string(exit.status)) +
                         ": " + last_line(log);
      }
    std::cout << member.status;
    if (member.figures.count("wall_time"))
      std::cout << " in " << std::setprecision(4) << member.figures["wall_time"] << " s";
    if (!member.message.empty())
      std::cout << ": " << member.message;
    std::cout << std::endl;
  }

  void Study::add_orders()
  {
    const auto refinement =
      std::find_if(sweeps.begin(), sweeps.end(), [](const Sweep &sweep) {
        return sweep.refinement;
      });
    if (refinement == sweeps.end())
      return;
    const unsigned int r = refinement - sweeps.begin();
    for (auto &member : members)
      {
        if (member.choice[r] == 0)
          continue;
        auto coarser_choice = member.choice;
        --coarser_choice[r];
        const auto coarser =
          std::find_if(members.begin(), members.end(), [&](const Member &other) {
            return other.choice == coarser_choice;
          });
        if (!member.figures.count("dofs_mean") || !coarser->figures.count("dofs_mean") ||
            !member.figures.count("dimension"))
          continue;
        const double dofs_ratio =
          member.figures.at("dofs_mean") / coarser->figures.at("dofs_mean");
        for (auto &[name, quantity] : member.quantities)
          {
            const auto other = coarser->quantities.find(name);
            if (other == coarser->quantities.end() || !quantity.error ||
                !other->second.error || *quantity.error <= 0 ||
                *other->second.error <= 0 || dofs_ratio <= 1)
              continue;
            // Errors against h ~ N^(-1/dim), N the mean DoF count.
            quantity.order = std::log(*other->second.error / *quantity.error) /
                             std::log(dofs_ratio) * member.figures.at("dimension");
          }
      }
  }

  std::vector<std::string> Study::quantity_names() const
  {
    std::vector<std::string> names;
    for (const auto &member : members)
      for (const auto &[name, quantity] : member.quantities)
        if (std::find(names.begin(), names.end(), name) == names.end())
          names.push_back(name);
    return names;
  }

  void Study::write_table() const
  {
    const auto                     names = quantity_names();
    std::ostringstream             table;
    const std::vector<std::string> figures{"steps",
                                           "cells_mean",
                                           "cells_max",
                                           "dofs_mean",
                                           "dofs_max",
                                           "wall_time",
                                           "core_seconds",
                                           "peak_memory_mib"};
    table << "run";
    for (const auto &sweep : sweeps)
      table << "," << csv_cell(sweep.name);
    table << ",status,exit_status,message";
    for (const auto &figure : figures)
      table << "," << figure;
    for (const auto &name : names)
      for (const char *part :
           {"", " reference", " error", " tolerance", " within tolerance", " order"})
        table << "," << csv_cell(name + part);
    table << "\n";
    for (const auto &member : members)
      {
        table << csv_cell(member.id);
        for (unsigned int s = 0; s < sweeps.size(); ++s)
          table << "," << csv_cell(sweeps[s].labels[member.choice[s]]);
        table << "," << csv_cell(member.status) << ","
              << (member.reused ? std::string() : std::to_string(member.exit_status))
              << "," << csv_cell(member.message);
        for (const auto &figure : figures)
          {
            const auto found = member.figures.find(figure);
            table << ","
                  << csv_number(found == member.figures.end()
                                  ? std::nullopt
                                  : std::optional(found->second));
          }
        for (const auto &name : names)
          {
            const auto     found = member.quantities.find(name);
            const Quantity quantity =
              found == member.quantities.end() ? Quantity() : found->second;
            table << "," << csv_number(quantity.value) << ","
                  << csv_number(quantity.reference) << "," << csv_number(quantity.error)
                  << "," << csv_number(quantity.tolerance) << ","
                  << (quantity.within_tolerance
                        ? (*quantity.within_tolerance ? "yes" : "no")
                        : "")
                  << "," << csv_number(quantity.order);
          }
        table << "\n";
      }
    std::ofstream out(output_directory + "/study.csv");
    out << table.str();
    if (!out)
      throw std::runtime_error("cannot write " + output_directory + "/study.csv");
  }

  void Study::plot() const
  {
    std::string sweep_list, refinement;
    for (const auto &sweep : sweeps)
      {
        sweep_list += (sweep_list.empty() ? "" : ",") + sweep.name;
        if (sweep.refinement)
          refinement = sweep.name;
      }
    const std::string log = output_directory + "/plot.log";
    ChildExit         exit;
    try
      {
        exit = run_child_process({RIPRAP_SOURCE_DIR "/scripts/plot_study",
                                  output_directory + "/study.csv",
                                  output_directory + "/study.png",
                                  "--sweeps",
                                  sweep_list,
                                  "--refinement",
                                  refinement},
                                 log,
                                 0);
      }
    catch (const std::runtime_error &)
      {}
    if (exit.status != 0)
      std::cout << "  no study.png (python3 with matplotlib is needed): "
                << last_line(log) << "\n";
  }

  int Study::run()
  {
    std::filesystem::create_directories(output_directory);
    std::cout << "riprap study " << file.file_name() << ": " << members.size()
              << " runs on " << ranks << " rank(s) each, in " << output_directory << "\n";
    bool failed = false;
    for (unsigned int i = 0; i < members.size(); ++i)
      {
        run_member(members[i], i + 1, members.size());
        failed = failed || members[i].status == "failed";
        // The table after each run: a study stopped half-way still has its rows.
        write_table();
      }
    add_orders();
    write_table();
    plot();

    std::cout << "  " << output_directory << "/study.csv";
    if (std::filesystem::exists(output_directory + "/study.png"))
      std::cout << ", " << output_directory << "/study.png";
    std::cout << "\n";
    for (const auto &member : members)
      {
        std::string orders;
        for (const auto &[name, quantity] : member.quantities)
          if (quantity.order)
            orders += (orders.empty() ? "" : ", ") + name + " " +
                      format_number(std::round(100 * *quantity.order) / 100);
        if (!orders.empty())
          std::cout << "  observed orders at " << member.id << ": " << orders << "\n";
      }
    return failed ? 2 : 0;
  }

  int run_study_file(const std::string &file_name, const std::string &executable)
  {
    try
      {
        const ParameterFile file(file_name, declare_study_parameters);
        Study               study(file, executable);
        return study.run();
      }
    catch (const InputError &error)
      {
        std::cerr << "riprap: error: " << error.what() << std::endl;
        return 1;
      }
  }
} // namespace riprap
