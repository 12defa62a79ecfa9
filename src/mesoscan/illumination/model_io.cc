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
    std::istringstream periods(text_of("periods", true));
    std::string token;
    while (periods >> token) {
      char* end = nullptr;
      const double p = std::strtod(token.c_str(), &end);
      Require(end && *end == '\0', where,
              "<periods>: '" + token + "' is not a number");
      model.phase.periods.push_back(p);
    }
    model.phase.steps = int_of("steps");
    const std::string gamma = text_of("gamma", false);
    if (!gamma.empty()) {
      char* end = nullptr;
      model.phase.gamma = std::strtod(gamma.c_str(), &end);
      Require(end && *end == '\0', where,
              "<gamma> must be a number, not '" + gamma + "'");
    }
    model.Check(where);
    const int patterns = int_of("numpatterns");
    Require(patterns == model.num_patterns(), where,
            "<numpatterns> is " + std::to_string(patterns) + " but " +
                std::to_string(model.phase.periods.size()) + " periods x " +
                std::to_string(model.phase.steps) + " steps x 2 axes make " +
                std::to_string(model.num_patterns()));
    return model;
  }
  model.horizontal_lights = int_of("horizontallights");
  model.vertical_lights = int_of("verticallights");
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
    std::ostringstream periods;
    periods.precision(10);
    for (std::size_t i = 0; i < model.phase.periods.size(); ++i)
      periods << (i ? " " : "") << model.phase.periods[i];
    std::ostringstream gamma;
    gamma.precision(10);
    gamma << model.phase.gamma;
    add("name", model.name);
    add("type", ModelTypeName(model.type));
    add("periods", periods.str());
    add("steps", std::to_string(model.phase.steps));
    add("gamma", gamma.str());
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
