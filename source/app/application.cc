#include <deal.II/base/convergence_table.h>
#include <deal.II/base/mpi.h>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <gyre/app/application.h>
#include <gyre/base/interruption.h>
#include <gyre/base/run_directory.h>
#include <gyre/physics/particle_parameters.h>
#include <gyre/solver/incompressible_flow.h>
#include <gyre/solver/passive_scalar.h>
#include <gyre/solver/two_fluid.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <map>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace gyre
{
  namespace
  {
    /// The parameters of the incompressible-flow case, parsed.
    struct FlowCase
    {
      MeshParameters   mesh;
      FlowParameters   flow;
      GasAloneSettings settings;

      explicit FlowCase(ParameterHandler &prm)
      {
        mesh.parse(prm);
        flow.parse(prm);
        settings.parse(prm);
      }
    };

    template <int dim>
    int
    run_case(ParameterHandler &prm, const MPI_Comm comm)
    {
      // Subsection Particles belongs to the two-fluid solver, which is being
      // built; its values are checked in every run already, so that a case
      // file written for it fails at once on a bad value.
      ParticleParameters particles;
      particles.parse(prm);
      if (prm.get("Case") == "two-fluid")
        {
          MeshParameters     mp;
          TwoFluidParameters tp;
          mp.parse(prm);
          tp.parse(prm);
          TwoFluidProblem<dim> problem(mp, tp, comm);
          problem.run(&prm);
          return 0;
        }
      if (prm.get("Case") == "incompressible-flow")
        {
          const FlowCase                 c(prm);
          IncompressibleFlowProblem<dim> problem(c.mesh, c.flow, comm, c.settings);
          problem.run(&prm);
          return 0;
        }
      MeshParameters          mp;
      PassiveScalarParameters p;
      mp.parse(prm);
      p.parse(prm);
      AssertThrow(!p.restart,
                  ExcMessage("Output/Restart: the " + prm.get("Case") +
                             " case has no checkpoints (the flow and two-fluid cases have); "
                             "it starts from its initial state"));
      PassiveScalarProblem<dim> problem(mp, p, comm);
      problem.run(&prm);
      return 0;
    }

    /// Flow: the u_θ error against the exact solution where there is one,
    /// else successive differences of the wall torques.
    template <int dim>
    int
    run_flow_convergence(ParameterHandler &prm, const unsigned int n_levels, const MPI_Comm comm)
    {
      const FlowCase        c(prm);
      const MeshParameters &mp    = c.mesh;
      const FlowParameters &fp    = c.flow;
      const bool            exact = fp.exact_solution != "none";
      std::ostringstream table;
      table << std::setw(6) << "level" << std::setw(10) << "cells" << std::setw(8) << "steps"
            << std::setw(13) << "mean dt" << std::setw(18)
            << (exact ? "u_theta error" : "torque change") << std::setw(8) << "order";
      std::vector<FlowSummary> runs;
      for (unsigned int k = 0; k < n_levels; ++k)
        {
          MeshParameters m = mp;
          FlowParameters f = fp;
          m.refinements += k;
          f.output_directory = fp.output_directory + "/level-" + std::to_string(m.refinements);
          IncompressibleFlowProblem<dim> problem(m, f, comm, c.settings);
          runs.push_back(problem.run(&prm));
        }
      for (const auto &[id, torque] : runs[0].torque)
        table << std::setw(14) << "torque " + std::to_string(id);
      table << "\n";
      auto measure = [&](const unsigned int k) {
        if (exact)
          return runs[k].u_theta_error;
        double d = 0;
        for (const auto &[id, torque] : runs[k].torque)
          d = std::max(d, std::abs(torque - runs[k - 1].torque.at(id)));
        return d;
      };
      for (unsigned int k = 0; k < runs.size(); ++k)
        {
          table << std::setw(6) << mp.refinements + k << std::setw(10) << runs[k].n_cells
                << std::setw(8) << runs[k].n_steps << std::setw(13) << std::setprecision(4)
                << runs[k].mean_dt << std::setw(18);
          if (exact || k > 0)
            table << measure(k);
          else
            table << "-";
          table << std::setw(8);
          if ((exact && k > 0) || k > 1)
            table << std::setprecision(3) << std::log2(measure(k - 1) / measure(k));
          else
            table << "-";
          for (const auto &[id, torque] : runs[k].torque)
            table << std::setw(14) << std::setprecision(6) << torque;
          table << "\n";
        }
      if (exact && runs.back().exact_torque > 0)
        table << "exact torque magnitude " << runs.back().exact_torque << "\n";
      if (Utilities::MPI::this_mpi_process(comm) == 0)
        std::cout << "\nConvergence under refinement in space and time (Δt from the "
                     "CFL and rotation limits):\n"
                  << table.str() << std::flush;
      return 0;
    }

    /// A two-fluid manufactured solution: each field's L1 and L2 error at
    /// the end, on successive refinements with Δt halved with h (the
    /// maximum time step; the CFL limit must not bind), and their orders.
    template <int dim>
    int
    run_two_fluid_convergence(ParameterHandler &prm, const unsigned int n_levels,
                              const MPI_Comm comm)
    {
      MeshParameters     mp;
      TwoFluidParameters tp;
      mp.parse(prm);
      tp.parse(prm);
      AssertThrow(tp.manufactured != "none",
                  ExcMessage("--convergence on the two-fluid case needs Two-fluid/Manufactured "
                             "solution = steady or unsteady (the other cases have no exact "
                             "solution)"));
      AssertThrow(tp.gas.max_dt < 1e99,
                  ExcMessage("--convergence on a manufactured solution refines Δt with h: "
                             "set Time/Maximum time step, small enough that the CFL limit "
                             "does not bind"));
      using Errors = typename TwoFluidProblem<dim>::ManufacturedErrors;
      const auto         names = Errors::names();
      ConvergenceTable   table;
      for (unsigned int k = 0; k < n_levels; ++k)
        {
          MeshParameters     m = mp;
          TwoFluidParameters p = tp;
          m.refinements += k;
          p.gas.max_dt = tp.gas.max_dt / std::pow(2., k);
          p.gas.output_directory =
            tp.gas.output_directory + "/level-" + std::to_string(m.refinements);
          TwoFluidProblem<dim> problem(m, p, comm);
          problem.run(&prm);
          const Errors e = problem.manufactured_errors();
          table.add_value("level", m.refinements);
          table.add_value("cells", e.n_cells);
          table.add_value("steps", e.n_steps);
          table.add_value("mean dt", e.mean_dt);
          for (unsigned int f = 0; f < Errors::n_fields; ++f)
            {
              table.add_value("L1 " + names[f], e.l1[f]);
              table.add_value("L2 " + names[f], e.l2[f]);
            }
        }
      table.set_scientific("mean dt", true);
      table.set_precision("mean dt", 3);
      for (unsigned int f = 0; f < Errors::n_fields; ++f)
        for (const std::string norm : {"L1 ", "L2 "})
          {
            table.set_scientific(norm + names[f], true);
            table.set_precision(norm + names[f], 3);
            table.evaluate_convergence_rates(norm + names[f], "cells",
                                             ConvergenceTable::reduction_rate_log2, dim);
          }
      if (Utilities::MPI::this_mpi_process(comm) == 0)
        {
          std::cout << "\nManufactured solution (" << tp.manufactured
                    << "): errors at t = end and their orders in h (Δt halved with h):\n";
          table.write_text(std::cout, TableHandler::org_mode_table);
          std::cout << std::flush;
        }
      return 0;
    }

    template <int dim>
    int
    run_convergence(ParameterHandler &prm, const unsigned int n_levels, const MPI_Comm comm)
    {
      if (prm.get("Case") == "incompressible-flow")
        return run_flow_convergence<dim>(prm, n_levels, comm);
      if (prm.get("Case") == "two-fluid")
        return run_two_fluid_convergence<dim>(prm, n_levels, comm);
      MeshParameters          mp;
      PassiveScalarParameters p;
      mp.parse(prm);
      p.parse(prm);
      AssertThrow(p.diffusivity == 0 && p.initial_condition == "blob",
                  ExcMessage("--convergence needs a case with an exact solution: the blob "
                             "with 'Diffusivity' = 0"));
      const std::string base_dir = p.output_directory;
      std::ostringstream table;
      table << std::setw(6) << "level" << std::setw(10) << "cells" << std::setw(8) << "steps"
            << std::setw(13) << "mean dt" << std::setw(14) << "L1 error" << std::setw(14)
            << "relative" << std::setw(8) << "order\n";
      double previous = -1;
      for (unsigned int k = 0; k < n_levels; ++k)
        {
          MeshParameters          m = mp;
          PassiveScalarParameters q = p;
          m.refinements += k;
          q.output_directory = base_dir + "/level-" + std::to_string(m.refinements);
          PassiveScalarProblem<dim> problem(m, q, comm);
          const auto                s = problem.run(&prm);
          table << std::setw(6) << m.refinements << std::setw(10) << s.n_cells << std::setw(8)
                << s.n_steps << std::setw(13) << std::setprecision(4) << s.mean_dt
                << std::setw(14) << s.l1_error << std::setw(14)
                << s.l1_error / s.l1_norm_exact;
          if (previous > 0)
            table << std::setw(8) << std::setprecision(3) << std::log2(previous / s.l1_error);
          table << "\n";
          previous = s.l1_error;
        }
      if (Utilities::MPI::this_mpi_process(comm) == 0)
        std::cout << "\nConvergence under refinement in space and time (Δt from the "
                     "CFL and rotation limits):\n"
                  << table.str() << std::flush;
      return 0;
    }
  } // namespace

  namespace
  {
    /// deal.II writes entry names in XML with every character other than
    /// [a-zA-Z0-9] as _XX (hex).
    std::string
    demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() && std::isxdigit(s[i + 1]) && std::isxdigit(s[i + 2]))
          {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    void
    print_tree(const boost::property_tree::ptree &tree, const std::string &indent, std::ostream &out)
    {
      // Entries first, then subsections, in declaration order.
      for (const bool entries : {true, false})
        for (const auto &[key, node] : tree)
          {
            const bool is_entry = node.find("value") != node.not_found();
            if (is_entry != entries)
              continue;
            if (is_entry)
              {
                out << indent << "set " << demangle(key) << " = "
                    << node.get<std::string>("default_value") << "\n";
                std::string doc = node.get<std::string>("documentation", "");
                std::istringstream words(doc);
                std::string        word, line;
                while (words >> word)
                  {
                    if (line.size() + word.size() > 74)
                      {
                        out << indent << "    # " << line << "\n";
                        line.clear();
                      }
                    line += (line.empty() ? "" : " ") + word;
                  }
                if (!line.empty())
                  out << indent << "    # " << line << "\n";
                out << indent << "    # pattern: " << node.get<std::string>("pattern_description")
                    << "\n";
              }
            else
              {
                out << indent << "subsection " << demangle(key) << "\n";
                print_tree(node, indent + "  ", out);
                out << indent << "end\n";
              }
          }
    }
  } // namespace

  void
  print_parameter_reference(const ParameterHandler &prm, std::ostream &out)
  {
    std::stringstream xml;
    prm.print_parameters(xml, static_cast<ParameterHandler::OutputStyle>(
                                ParameterHandler::XML | ParameterHandler::KeepDeclarationOrder));
    boost::property_tree::ptree tree;
    boost::property_tree::read_xml(xml, tree);
    out << "# Every parameter of Gyre with its default, its documentation and the\n"
        << "# values it accepts. A case file sets only what differs from the defaults.\n\n";
    print_tree(tree.get_child("ParameterHandler"), "", out);
  }

  void
  declare_all_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Dimension",
                      "2",
                      Patterns::Integer(2, 3),
                      "Space dimension of the case (2 or 3).");
    prm.declare_entry("Case",
                      "rotating-scalar",
                      Patterns::Selection("rotating-scalar|incompressible-flow|two-fluid"),
                      "rotating-scalar: a passive scalar carried by a prescribed "
                      "solid-body rotation through the spinning rotor (V1). "
                      "incompressible-flow: one incompressible phase, pressure-based "
                      "fractional step (subsection Flow). two-fluid: gas (subsection "
                      "Flow) and particles (subsection Particles), subsection Two-fluid.");
    MeshParameters::declare(prm);
    RunParameters::declare(prm);
    PassiveScalarParameters::declare(prm);
    FlowParameters::declare(prm);
    ParticleParameters::declare(prm);
    TwoFluidParameters::declare(prm);
  }

  namespace
  {
    /// The text of a parameter file, or an error that says why it cannot be
    /// read: "not found" and "not readable" need different fixes.
    std::string
    read_text(const std::string &file, const std::string &included_from)
    {
      namespace fs = std::filesystem;
      const std::string what =
        included_from.empty() ? "the parameter file '" + file + "'" :
                                "'" + file + "' (included from " + included_from + ")";
      std::error_code ec;
      const fs::file_status status = fs::status(file, ec);
      AssertThrow(fs::exists(status), ExcMessage("cannot open " + what + ": no such file"));
      AssertThrow(!fs::is_directory(status),
                  ExcMessage(what + " is a directory, not a parameter file"));
      std::ifstream in(file, std::ios::binary);
      const int     error = errno;
      AssertThrow(in, ExcMessage(what + " exists but cannot be read (" + std::strerror(error) + ")"));
      std::ostringstream text;
      text << in.rdbuf();
      AssertThrow(!in.bad(), ExcMessage("reading " + what + " failed"));
      return text.str();
    }

    /// deal.II's keywords: in lower or upper case, then a blank or the end.
    bool
    starts_with_keyword(const std::string &line, const std::string &keyword)
    {
      if (line.size() < keyword.size() ||
          (line.size() > keyword.size() &&
           !std::isspace(static_cast<unsigned char>(line[keyword.size()]))))
        return false;
      std::string upper = keyword;
      for (char &c : upper)
        c = std::toupper(static_cast<unsigned char>(c));
      const std::string head = line.substr(0, keyword.size());
      return head == keyword || head == upper;
    }

    /**
     * What deal.II's parser does not check: a file that includes itself
     * (deal.II recurses until the stack overflows), a key set twice in one
     * file (deal.II keeps the last one silently, so one of the two lines is
     * a mistake), a byte-order mark in an included file, and a file that
     * sets nothing (deal.II would run the default case). The lines are
     * read as deal.II reads them: '#' starts a comment, a trailing '\'
     * continues a line, keywords in lower or upper case, include paths
     * relative to the working directory.
     */
    void
    scan_parameter_file(const std::string        &file,
                        const std::string        &text,
                        std::vector<std::string> &chain,
                        unsigned int             &n_set)
    {
      namespace fs = std::filesystem;
      std::error_code ec;
      const fs::path  canonical = fs::weakly_canonical(file, ec);
      chain.push_back(ec ? file : canonical.string());
      std::istringstream           lines(text);
      std::string                  raw, line;
      unsigned int                 line_no = 0, first_line = 0;
      std::vector<std::string>     path;
      std::map<std::string, unsigned int> seen;
      while (std::getline(lines, raw))
        {
          ++line_no;
          if (!raw.empty() && raw.back() == '\r')
            raw.pop_back();
          // Comments go before continuations, as in deal.II.
          std::string stripped;
          for (std::size_t i = 0; i < raw.size(); ++i)
            if (raw[i] == '\\' && i + 1 < raw.size() && raw[i + 1] == '#')
              {
                stripped += '#';
                ++i;
              }
            else if (raw[i] == '#')
              break;
            else
              stripped += raw[i];
          if (line.empty())
            first_line = line_no;
          const std::string trimmed = Utilities::trim(stripped);
          if (!trimmed.empty() && trimmed.back() == '\\')
            {
              line += trimmed.substr(0, trimmed.size() - 1) + " ";
              continue;
            }
          line += trimmed;
          const std::string statement = Utilities::trim(line);
          line.clear();
          if (starts_with_keyword(statement, "subsection"))
            path.push_back(Utilities::trim(statement.substr(10)));
          else if (starts_with_keyword(statement, "end"))
            {
              if (!path.empty())
                path.pop_back();
            }
          else if (starts_with_keyword(statement, "set"))
            {
              const auto eq = statement.find('=');
              if (eq == std::string::npos)
                continue; // deal.II reports it
              std::string key;
              for (const std::string &s : path)
                key += s + "/";
              key += Utilities::trim(statement.substr(3, eq - 3));
              const auto [where, fresh] = seen.emplace(key, first_line);
              AssertThrow(fresh,
                          ExcMessage(file + ": '" + key + "' is set twice, in line " +
                                     std::to_string(where->second) + " and in line " +
                                     std::to_string(first_line) +
                                     " (remove one: only the last would count)"));
              ++n_set;
            }
          else if (starts_with_keyword(statement, "include"))
            {
              const std::string included = Utilities::trim(statement.substr(7));
              const fs::path    target   = fs::weakly_canonical(included, ec);
              const std::string id       = ec ? included : target.string();
              for (const std::string &c : chain)
                if (c == id)
                  {
                    std::string cycle;
                    for (const std::string &f : chain)
                      cycle += f + " -> ";
                    AssertThrow(false,
                                ExcMessage(file + ", line " + std::to_string(first_line) +
                                           ": the include of '" + included +
                                           "' is circular (" + cycle + id +
                                           "): a parameter file cannot include itself"));
                  }
              const std::string where = "'" + file + "', line " + std::to_string(first_line);
              const std::string sub   = read_text(included, where);
              AssertThrow(sub.compare(0, 3, "\xEF\xBB\xBF") != 0,
                          ExcMessage("'" + included + "' (included from " + where +
                                     ") starts with a UTF-8 byte-order mark; save it without"));
              scan_parameter_file(included, sub, chain, n_set);
            }
        }
      chain.pop_back();
    }
  } // namespace

  void
  read_parameter_file(ParameterHandler &prm, const std::string &file)
  {
    std::string text = read_text(file, "");
    const bool  structured =
      file.size() >= 4 && (file.substr(file.size() - 4) == ".xml" ||
                           (file.size() >= 5 && file.substr(file.size() - 5) == ".json"));
    try
      {
        if (structured)
          {
            prm.parse_input(file, "", false, true);
            return;
          }
        // An editor's byte-order mark is no part of the first key.
        if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
          text.erase(0, 3);
        std::vector<std::string> chain;
        unsigned int             n_set = 0;
        scan_parameter_file(file, text, chain, n_set);
        AssertThrow(n_set > 0,
                    ExcMessage("the parameter file '" + file +
                               "' sets no parameter (it is empty or holds only comments); "
                               "gyre --print-parameters lists them all"));
        std::istringstream in(text);
        prm.parse_input(in, file, "", false);
      }
    catch (const std::exception &e)
      {
        // deal.II's parser names the file and line itself.
        const std::string m = message_of(e);
        AssertThrow(false, ExcMessage(m.find(file) == std::string::npos ? file + ": " + m : m));
      }
  }

  namespace
  {
    /// deal.II's XML names: every character other than [a-zA-Z0-9] as _XX.
    std::string
    mangle(const std::string &s)
    {
      std::ostringstream out;
      for (const char c : s)
        if (std::isalnum(static_cast<unsigned char>(c)))
          out << c;
        else
          out << '_' << std::hex << std::setw(2) << std::setfill('0')
              << int(static_cast<unsigned char>(c));
      return out.str();
    }
  } // namespace

  void
  apply_override(ParameterHandler &prm, const std::string &text)
  {
    const auto eq = text.find('=');
    AssertThrow(eq != std::string::npos && eq > 0,
                ExcMessage("--set '" + text + "': expected 'Section/Key=value'"));
    const std::vector<std::string> path =
      Utilities::split_string_list(text.substr(0, eq), '/');
    const std::string value = Utilities::trim(text.substr(eq + 1));
    // deal.II's enter_subsection() creates a subsection it does not know,
    // so that a misspelt one would be blamed on the key.
    {
      std::stringstream xml;
      prm.print_parameters(xml, ParameterHandler::XML);
      boost::property_tree::ptree tree;
      boost::property_tree::read_xml(xml, tree);
      const boost::property_tree::ptree *node = &tree.get_child("ParameterHandler");
      std::string                        known;
      for (unsigned int depth = 0; depth + 1 < path.size(); ++depth)
        {
          const auto child = node->find(mangle(path[depth]));
          const bool is_subsection =
            child != node->not_found() && child->second.find("value") == child->second.not_found();
          AssertThrow(is_subsection,
                      ExcMessage("--set '" + text + "': there is no subsection '" + path[depth] +
                                 "'" + (known.empty() ? "" : " in subsection '" + known + "'") +
                                 " (gyre --print-parameters lists them)"));
          known += (known.empty() ? "" : "/") + path[depth];
          node = &child->second;
        }
    }
    unsigned int      depth = 0;
    try
      {
        for (; depth + 1 < path.size(); ++depth)
          prm.enter_subsection(path[depth]);
        prm.set(path.back(), value);
      }
    catch (const std::exception &e)
      {
        for (; depth > 0; --depth)
          prm.leave_subsection();
        AssertThrow(false, ExcMessage("--set '" + text + "': " + message_of(e)));
      }
    for (; depth > 0; --depth)
      prm.leave_subsection();
  }

  namespace
  {
    /// A command-line error: named by rank 0, exit status 2.
    struct UsageError : std::runtime_error
    {
      using std::runtime_error::runtime_error;
    };

    /// A count given on the command line: digits only, no sign, within
    /// [1, limit] (std::stoul takes "-1" as 2^64 - 1 and "2abc" as 2).
    unsigned int
    parse_count(const std::string &flag, const std::string &text, const unsigned int limit)
    {
      bool digits = !text.empty() && text.size() <= 9;
      for (const char c : text)
        digits &= std::isdigit(static_cast<unsigned char>(c)) != 0;
      const unsigned long value = digits ? std::stoul(text) : 0;
      if (!digits || value < 1 || value > limit)
        throw UsageError(flag + " takes a whole number from 1 to " + std::to_string(limit) +
                         ", not '" + text + "'");
      return static_cast<unsigned int>(value);
    }
  } // namespace

  int
  run_application(int argc, char **argv)
  {
    const MPI_Comm comm = MPI_COMM_WORLD;
    const bool     root = Utilities::MPI::this_mpi_process(comm) == 0;
    const std::string usage =
      "usage: gyre [--set 'Section/Key=value' ...] case.prm\n"
      "       gyre --convergence N case.prm   run N successive refinements, print the error table\n"
      "       gyre --restart case.prm         go on from the checkpoint in the case's Output/Directory\n"
      "       gyre --print-parameters         every parameter with default, pattern, documentation\n"
      "       gyre --help                     this text\n"
      "  --set overrides one entry of the file, e.g. --set 'Time/End time=20'\n"
      "  (subsections separated by '/'; checked like the file's entries).\n";
    std::vector<std::string> overrides;
    std::string              file;
    unsigned int             levels           = 0;
    bool                     print_parameters = false;
    try
      {
        const std::vector<std::string> args(argv + 1, argv + argc);
        for (std::size_t k = 0; k < args.size(); ++k)
          {
            const std::string &a = args[k];
            auto value_of = [&]() -> const std::string & {
              if (k + 1 >= args.size())
                throw UsageError(a + " needs a value");
              return args[++k];
            };
            if (a == "--help" || a == "-h")
              {
                if (root)
                  std::cout << usage;
                return 0;
              }
            else if (a == "--set")
              overrides.push_back(value_of());
            else if (a == "--restart")
              overrides.push_back("Output/Restart=true");
            else if (a == "--convergence")
              // The limit is that of Mesh/Refinements, checked again below
              // with the case's own refinements.
              levels = parse_count(a, value_of(), 7);
            else if (a == "--print-parameters")
              print_parameters = true;
            else if (a.size() > 1 && a[0] == '-')
              throw UsageError("unknown option '" + a + "'");
            else if (!file.empty())
              throw UsageError("one parameter file only, not '" + file + "' and '" + a + "'");
            else
              file = a;
          }
        if (print_parameters && (!file.empty() || levels > 0 || !overrides.empty()))
          throw UsageError("--print-parameters takes no other argument");
        if (!print_parameters && file.empty())
          throw UsageError("no parameter file given");
      }
    catch (const UsageError &e)
      {
        if (root)
          std::cerr << "gyre: error: " << e.what() << "\n" << usage;
        return 2;
      }

    ParameterHandler prm;
    declare_all_parameters(prm);
    if (print_parameters)
      {
        if (root)
          print_parameter_reference(prm, std::cout);
        return 0;
      }

    install_interrupt_handlers();
    try
      {
        read_parameter_file(prm, file);
        for (const std::string &o : overrides)
          apply_override(prm, o);
        const int dim = prm.get_integer("Dimension");
        if (levels > 0)
          {
            prm.enter_subsection("Mesh");
            const long refinements = prm.get_integer("Refinements");
            const std::string type = prm.get("Type");
            prm.leave_subsection();
            AssertThrow(type != "gmsh",
                        ExcMessage("--convergence refines the built-in meshes; Mesh/Type = "
                                   "gmsh is refined in Gmsh"));
            AssertThrow(refinements + levels - 1 <= 6,
                        ExcMessage("--convergence " + std::to_string(levels) + " from " +
                                   "Mesh/Refinements = " + std::to_string(refinements) +
                                   " would need " + std::to_string(refinements + levels - 1) +
                                   " refinements; 6 is the most"));
            return dim == 2 ? run_convergence<2>(prm, levels, comm) :
                              run_convergence<3>(prm, levels, comm);
          }
        return dim == 2 ? run_case<2>(prm, comm) : run_case<3>(prm, comm);
      }
    catch (const std::exception &e)
      {
        // Input, mesh and solver errors are raised on every rank alike; rank
        // 0 reports them.
        if (root)
          std::cerr << "gyre: error: " << message_of(e) << std::endl;
        return 1;
      }
  }
} // namespace gyre
