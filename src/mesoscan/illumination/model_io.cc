#include "mesoscan/illumination/model_io.h"

#include <cmath>
#include <fstream>
#include <pugixml.hpp>
#include <sstream>
#include <vector>

#include "mesoscan/illumination/demultiplex.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;

Eigen::MatrixXf ReadMatrixText(const fs::path& path) {
  const std::string where = path.string();
  std::istringstream in(ReadTextFile(path));
  std::vector<std::vector<float>> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::vector<float> row;
    std::string token;
    while (ls >> token) {
      char* end = nullptr;
      const float v = std::strtof(token.c_str(), &end);
      Require(end && *end == '\0', where,
              "line " + std::to_string(line_no) + ": '" + token +
                  "' is not a number");
      Require(std::isfinite(v), where,
              "line " + std::to_string(line_no) + ": non-finite value");
      row.push_back(v);
    }
    if (row.empty()) continue;
    if (!rows.empty() && row.size() != rows[0].size())
      throw InputError(where + ": line " + std::to_string(line_no) + " has " +
                       std::to_string(row.size()) + " values, line 1 has " +
                       std::to_string(rows[0].size()));
    rows.push_back(std::move(row));
  }
  Require(!rows.empty(), where, "empty matrix file");
  Eigen::MatrixXf m(rows.size(), rows[0].size());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c];
  return m;
}

void WriteMatrixText(const fs::path& path, const Eigen::MatrixXf& m) {
  std::ostringstream out;
  out.precision(9);
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) out << (c ? " " : "") << m(r, c);
    out << '\n';
  }
  WriteTextFile(path, out.str());
}

Model ReadModel(const fs::path& path) {
  const std::string where = path.string();
  const std::string text = ReadTextFile(path);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_string(text.c_str());
  Require(static_cast<bool>(parsed), where,
          std::string("not valid XML (") + parsed.description() + ")");
  pugi::xml_node root = doc.child("multiplexedilluminaton");
  if (!root) root = doc.child("multiplexedillumination");
  Require(static_cast<bool>(root), where,
          "no <multiplexedilluminaton> root element");
  auto text_of = [&](const char* tag, bool required) -> std::string {
    const pugi::xml_node node = root.child(tag);
    Require(!required || node, where, std::string("missing <") + tag + ">");
    return node ? std::string(node.text().get()) : std::string();
  };
  auto int_of = [&](const char* tag) {
    const std::string s = text_of(tag, true);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    Require(!s.empty() && end && *end == '\0', where,
            std::string("<") + tag + "> must be an integer, not '" + s + "'");
    Require(v > 0 && v < (1L << 24), where,
            std::string("<") + tag + "> must be positive");
    return static_cast<int>(v);
  };
  Model model;
  model.name = text_of("name", false);
  try {
    model.type = ParseModelType(text_of("type", true));
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  if (model.type == ModelType::kPhaseShift) {
    auto numbers_of = [&](const char* tag, bool required) {
      std::istringstream in(text_of(tag, required));
      std::vector<double> values;
      std::string token;
      while (in >> token) {
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        Require(end && *end == '\0', where,
                std::string("<") + tag + ">: '" + token + "' is not a number");
        values.push_back(v);
      }
      return values;
    };
    auto number_of = [&](const char* tag, double fallback) {
      const std::vector<double> v = numbers_of(tag, false);
      Require(v.size() <= 1, where,
              std::string("<") + tag + "> must be one number");
      return v.empty() ? fallback : v[0];
    };
    // <periods> holds both axes' unless <periods_y> is given; unit="cycles":
    // cycles across the desktop instead of pixels.
    model.phase.periods = numbers_of("periods", true);
    model.phase.periods_y = numbers_of("periods_y", false);
    const std::string unit = root.child("periods").attribute("unit").value();
    Require(unit.empty() || unit == "pixels" || unit == "cycles", where,
            "<periods unit=\"" + unit + "\">: use pixels or cycles");
    model.phase.cycles = unit == "cycles";
    model.phase.steps = int_of("steps");
    model.phase.gamma = number_of("gamma", 2.2);
    const std::vector<double> origin = numbers_of("origin", false);
    const std::vector<double> direction = numbers_of("direction", false);
    Require(origin.empty() || origin.size() == 2, where,
            "<origin> must be two numbers (x y)");
    Require(direction.empty() || direction.size() == 2, where,
            "<direction> must be two numbers (x y), each 1 or -1");
    for (int a = 0; a < 2; ++a) {
      Require(direction.empty() || direction[a] == 1 || direction[a] == -1,
              where, "<direction> values must be 1 or -1");
      if (!origin.empty()) model.phase.origin[a] = origin[a];
      if (!direction.empty())
        model.phase.direction[a] = static_cast<int>(direction[a]);
    }
    const std::vector<double> range = numbers_of("values", false);
    Require(range.empty() || range.size() == 2, where,
            "<values> must be two numbers (min max of the shown values)");
    if (!range.empty()) {
      model.phase.value_min = range[0];
      model.phase.value_max = range[1];
    }
    model.Check(where);
    const int patterns = int_of("numpatterns");
    Require(patterns == model.num_patterns(), where,
            "<numpatterns> is " + std::to_string(patterns) + " but " +
                std::to_string(model.phase.NumPeriods(0)) + " + " +
                std::to_string(model.phase.NumPeriods(1)) + " periods x " +
                std::to_string(model.phase.steps) + " steps make " +
                std::to_string(model.num_patterns()));
    return model;
  }
  model.horizontal_lights = int_of("horizontallights");
  model.vertical_lights = int_of("verticallights");
  Require(
      static_cast<long long>(model.horizontal_lights) * model.vertical_lights <=
          kMaxLights,
      where,
      "more than " + std::to_string(kMaxLights) +
          " lights (horizontallights x verticallights)");
  const int patterns = int_of("numpatterns");
  const fs::path dir = path.parent_path();
  const std::string multiplex = text_of("multiplex", true);
  Require(!multiplex.empty(), where, "<multiplex> names no file");
  if (model.type == ModelType::kSingle) {
    // S = T = I: the files exist for the thesis's format; reading 2 N^2
    // numbers back would only cost memory.
    Require(patterns == model.num_lights(), where,
            "a SINGLE model needs <numpatterns> equal to the number of lights");
    Require(fs::exists(dir / multiplex), where,
            "missing matrix file " + (dir / multiplex).string());
    return model;
  }
  model.multiplex = ReadMatrixText(dir / multiplex);
  Require(model.multiplex.rows() == patterns, where,
          "<numpatterns> is " + std::to_string(patterns) + " but " + multiplex +
              " has " + std::to_string(model.multiplex.rows()) + " rows");
  const std::string demultiplex = text_of("demultiplex", false);
  if (!demultiplex.empty()) {
    model.demultiplex = ReadMatrixText(dir / demultiplex);
  }
  model.Check(where);
  if (demultiplex.empty()) {
    try {
      model.demultiplex =
          DemultiplexClosedForm(model.multiplex.cast<double>()).cast<float>();
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  return model;
}

namespace {

// The identity as matrix text, row by row (SINGLE models of many lights).
void WriteIdentityText(const fs::path& path, int n) {
  WriteAtomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary);
    Require(static_cast<bool>(out), path.string(), "cannot open for writing");
    std::string row(2 * static_cast<std::size_t>(n), ' ');
    for (int i = 0; i < n; ++i) row[2 * i] = '0';
    row.back() = '\n';
    for (int i = 0; i < n; ++i) {
      row[2 * i] = '1';
      out.write(row.data(), static_cast<std::streamsize>(row.size()));
      row[2 * i] = '0';
    }
    Require(static_cast<bool>(out), path.string(), "write failed");
  });
}

}  // namespace

void WriteModel(const fs::path& path, const Model& model) {
  model.Check(path.string());
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  pugi::xml_node root = doc.append_child("multiplexedilluminaton");
  auto add = [&](const char* tag, const std::string& value) {
    root.append_child(tag).text().set(value.c_str());
  };
  if (model.type == ModelType::kPhaseShift) {
    auto numbers = [](const std::vector<double>& values) {
      std::ostringstream text;
      text.precision(12);
      for (std::size_t i = 0; i < values.size(); ++i)
        text << (i ? " " : "") << values[i];
      return text.str();
    };
    const PhaseShiftCode& c = model.phase;
    add("name", model.name);
    add("type", ModelTypeName(model.type));
    add("periods", numbers(c.periods));
    if (c.cycles) root.child("periods").append_attribute("unit") = "cycles";
    if (!c.periods_y.empty()) add("periods_y", numbers(c.periods_y));
    add("steps", std::to_string(c.steps));
    add("gamma", numbers({c.gamma}));
    if (c.origin[0] != 0 || c.origin[1] != 0 || c.direction[0] != 1 ||
        c.direction[1] != 1) {
      add("origin", numbers({c.origin[0], c.origin[1]}));
      add("direction",
          numbers({double(c.direction[0]), double(c.direction[1])}));
    }
    if (c.value_min != 0 || c.value_max != 255)
      add("values", numbers({c.value_min, c.value_max}));
    add("numpatterns", std::to_string(model.num_patterns()));
    std::ostringstream out;
    doc.save(out, "  ");
    WriteTextFile(path, out.str());
    return;
  }
  const std::string stem = path.stem().string();
  const std::string s_name = stem + ".multiplex.txt";
  const std::string t_name = stem + ".demultiplex.txt";
  if (model.type == ModelType::kSingle) {
    WriteIdentityText(path.parent_path() / s_name, model.num_lights());
    WriteIdentityText(path.parent_path() / t_name, model.num_lights());
  } else {
    WriteMatrixText(path.parent_path() / s_name, model.multiplex);
  }
  if (model.type != ModelType::kSingle && model.demultiplex.size() > 0)
    WriteMatrixText(path.parent_path() / t_name, model.demultiplex);
  add("name", model.name);
  add("type", ModelTypeName(model.type));
  add("horizontallights", std::to_string(model.horizontal_lights));
  add("verticallights", std::to_string(model.vertical_lights));
  add("numpatterns", std::to_string(model.num_patterns()));
  add("multiplex", s_name);
  if (model.type == ModelType::kSingle || model.demultiplex.size() > 0)
    add("demultiplex", t_name);
  std::ostringstream out;
  doc.save(out, "  ");
  WriteTextFile(path, out.str());
}

}  // namespace mesoscan
