// apps/ftforce/cmd_paper.cpp — `ftforce paper`: the paper's Tables 3, 4, 7 and 8 laid out as
// the paper lays them out, the printed value beside each computed one, and the optimum of
// Eq. (32) as an extra column. Thin over ftforce::paper (the library does the work).
#include "cli_common.hpp"

#include "ftforce/paper.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <memory>
#include <sstream>

namespace ftforce::cli {
namespace {

struct PaperOptions {
  std::string format = "table";
  std::string prefer = "robot";
  std::string output;
};

// Row label as the paper's columns read: quantity and joint or component.
std::string row_label(const paper::Cell& cell) {
  static const char* components[] = {"fx", "fy", "fz"};
  std::string label = paper::to_string(cell.quantity);
  if (cell.quantity == paper::Quantity::Torque) return label + ", joint " + std::to_string(cell.index + 1);
  return label + ", " + components[cell.index];
}

std::string number(double value) { return fixed(value, 2); }

std::string table_text(const paper::Reproduction& rep, Prefer prefer) {
  std::ostringstream out;
  out << "ftforce paper: the case studies of \"Minimal Force Jump within Human and Assistive Robot Cooperation\"\n"
      << "Jumps are printed as the paper prints them, as the shortfall F - F~ (N); torques in N m.\n"
      << "'ok' marks a computed value within 0.01 of the printed one. The optimal column solves\n"
      << "Eq. (32) jointly under the human's limit (prefer " << to_string(prefer) << ").\n";
  for (const paper::Table& t : rep.tables) {
    const paper::CaseStudy& cs = rep.cases[static_cast<std::size_t>(t.case_index)];
    int printed = 0, agreed = 0;
    out << "\nTable " << t.number << ": " << t.title << " (" << cs.chain.name() << ", joint "
        << cs.faults.to_string() << " locked)\n";
    out << "  " << std::left << std::setw(48) << "quantity" << std::right << std::setw(10) << "ftforce"
        << std::setw(10) << "paper" << std::setw(5) << "" << std::setw(10) << "optimal" << "\n";
    for (const paper::Cell& c : t.cells) {
      out << "  " << std::left << std::setw(48) << row_label(c) << std::right;
      if (c.locked) {
        out << std::setw(10) << "locked" << std::setw(10) << "Locked" << std::setw(5) << "" << std::setw(10) << "locked";
      } else {
        out << std::setw(10) << number(c.computed) << std::setw(10) << (c.printed ? number(*c.printed) : "-")
            << std::setw(5) << (c.printed ? (c.agrees() ? "ok" : "x") : "")
            << std::setw(10) << number(paper::paper_value(t.optimal, c.quantity, c.index));
      }
      out << "\n";
      printed += c.printed ? 1 : 0;
      agreed += c.agrees() ? 1 : 0;
    }
    out << "  |final jump|: " << fixed(t.result.final_jump_norm, 4) << " N (" << to_string(t.result.status)
        << "); optimal " << fixed(t.optimal.final_jump_norm, 4) << " N (" << to_string(t.optimal.status) << ")\n";
    out << "  " << agreed << " of " << printed << " printed values reproduced";
    if (!t.reproducible) out << "; the printed table is not reproducible: " << t.note;
    out << "\n";
  }
  out << "\n" << rep.reproduced_count() << " of " << rep.printed_count() << " printed values reproduced\n";
  return out.str();
}

nlohmann::json result_json(const Result& r) {
  nlohmann::json j;
  j["status"] = to_string(r.status);
  j["final_jump"] = std::vector<double>(r.final_jump.data(), r.final_jump.data() + r.final_jump.size());
  j["final_jump_norm"] = r.final_jump_norm;
  nlohmann::json torque = nlohmann::json::array();
  for (Eigen::Index k = 0; k < r.torque.size(); ++k) {
    if ((r.locked >> k) & 1u) {
      torque.push_back(nullptr);
    } else {
      torque.push_back(r.torque[k]);
    }
  }
  j["torque"] = torque;
  j["manipulator_force"] = std::vector<double>(r.manipulator_force.data(), r.manipulator_force.data() + r.manipulator_force.size());
  j["human_force"] = std::vector<double>(r.human_force.data(), r.human_force.data() + r.human_force.size());
  return j;
}

std::string json_text(const paper::Reproduction& rep, Prefer prefer) {
  nlohmann::json doc;
  doc["prefer"] = to_string(prefer);
  doc["jump_convention"] = "tables print jumps as the shortfall F - F~; results give dF = F~ - F";
  doc["tables"] = nlohmann::json::array();
  for (const paper::Table& t : rep.tables) {
    nlohmann::json table;
    table["number"] = t.number;
    table["title"] = t.title;
    table["case"] = rep.cases[static_cast<std::size_t>(t.case_index)].name;
    table["strategy"] = to_string(t.strategy);
    table["reproducible"] = t.reproducible;
    if (!t.reproducible) table["note"] = t.note;
    table["cells"] = nlohmann::json::array();
    for (const paper::Cell& c : t.cells) {
      nlohmann::json cell;
      cell["quantity"] = paper::key(c.quantity);
      cell["index"] = c.index + 1;  // 1-based joint or component
      cell["computed"] = c.locked ? nlohmann::json(nullptr) : nlohmann::json(c.computed);
      cell["printed"] = c.printed ? nlohmann::json(*c.printed) : nlohmann::json(nullptr);
      cell["agrees"] = c.agrees();
      cell["optimal"] = c.locked ? nlohmann::json(nullptr) : nlohmann::json(paper::paper_value(t.optimal, c.quantity, c.index));
      table["cells"].push_back(cell);
    }
    table["result"] = result_json(t.result);
    table["optimal"] = result_json(t.optimal);
    doc["tables"].push_back(table);
  }
  doc["printed"] = rep.printed_count();
  doc["reproduced"] = rep.reproduced_count();
  return doc.dump(2) + "\n";
}

}  // namespace

void register_paper(CLI::App& app, CommandRunner& run) {
  auto options = std::make_shared<PaperOptions>();
  CLI::App* sub = app.add_subcommand("paper", "Reproduce the paper's Tables 3, 4, 7 and 8, with the optimum beside them");
  add_format_option(*sub, options->format);
  sub->add_option("--prefer", options->prefer, "Tie-break of the optimal column: robot | human")
      ->check(one_of({"robot", "human"}))
      ->type_name("robot|human");
  add_output_option(*sub, options->output);
  run.add(sub, [options] {
    const Prefer prefer = options->prefer == "human" ? Prefer::Human : Prefer::Robot;
    const paper::Reproduction rep = paper::reproduce(prefer);
    const std::string text = parse_format(options->format) == Format::Json ? json_text(rep, prefer) : table_text(rep, prefer);
    write_output(options->output, text);
    return kExitOk;
  });
}

}  // namespace ftforce::cli
