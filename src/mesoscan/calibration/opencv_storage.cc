#include "mesoscan/calibration/opencv_storage.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <pugixml.hpp>
#include <sstream>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/parse.h"

namespace mesoscan {
namespace {

constexpr std::size_t kMaxBytes = 1 << 20;

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// OpenCV writes strings in double quotes.
std::string Unquoted(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"')
    return s.substr(1, s.size() - 2);
  return s;
}

// The numbers of `text` separated by spaces, commas or newlines.
std::vector<double> Numbers(const std::string& text, const std::string& where,
                            const std::string& name) {
  std::vector<double> out;
  std::string token;
  std::istringstream in(text);
  while (in >> token) {
    while (!token.empty() && token.back() == ',') token.pop_back();
    if (token.empty()) continue;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &end);
    Require(end && *end == '\0' && errno != ERANGE, where,
            name + ": '" + token.substr(0, 40) + "' is not a number");
    out.push_back(v);
  }
  return out;
}

StorageMatrix MatrixOf(const std::string& rows, const std::string& cols,
                       const std::string& data, int max_values,
                       const std::string& where, const std::string& name) {
  StorageMatrix m;
  m.rows = ParseCount(rows, max_values);
  m.cols = ParseCount(cols, max_values);
  Require(m.rows >= 0 && m.cols >= 0, where,
          name + ": rows and cols must be whole numbers up to " +
              std::to_string(max_values));
  Require(static_cast<long long>(m.rows) * m.cols <= max_values, where,
          name + " of " + std::to_string(m.rows) + "x" +
              std::to_string(m.cols) + " values; at most " +
              std::to_string(max_values));
  m.data = Numbers(data, where, name);
  Require(m.data.size() == static_cast<std::size_t>(m.rows) * m.cols, where,
          name + " has " + std::to_string(m.data.size()) + " numbers for " +
              std::to_string(m.rows) + "x" + std::to_string(m.cols));
  return m;
}

void ReadXml(const std::string& text, int max_values, const std::string& where,
             OpenCvStorage* out) {
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_string(text.c_str());
  Require(static_cast<bool>(parsed), where,
          std::string("not valid XML (") + parsed.description() + ")");
  const pugi::xml_node root = doc.child("opencv_storage");
  Require(static_cast<bool>(root), where, "no <opencv_storage> root element");
  for (const pugi::xml_node& n : root.children()) {
    if (n.type() != pugi::node_element) continue;
    const std::string name = n.name();
    if (std::string(n.attribute("type_id").value()) == "opencv-matrix")
      out->matrices[name] =
          MatrixOf(Trim(n.child_value("rows")), Trim(n.child_value("cols")),
                   n.child_value("data"), max_values, where, name);
    else
      out->scalars[name] = Unquoted(Trim(n.child_value()));
  }
}

void ReadYaml(const std::string& text, int max_values, const std::string& where,
              OpenCvStorage* out) {
  std::istringstream in(text);
  std::string line, matrix;  // matrix: the key of the open matrix node
  std::map<std::string, std::string> fields;
  bool in_data = false;
  auto close_matrix = [&] {
    if (matrix.empty()) return;
    Require(!in_data, where, matrix + ": data not closed with ']'");
    out->matrices[matrix] = MatrixOf(fields["rows"], fields["cols"],
                                     fields["data"], max_values, where, matrix);
    matrix.clear();
    fields.clear();
  };
  while (std::getline(in, line)) {
    if (const std::size_t hash = line.find('#'); hash != std::string::npos)
      line.resize(hash);
    if (in_data) {
      const std::size_t close = line.find(']');
      fields["data"].append(" ").append(line, 0, close);
      in_data = close == std::string::npos;
      continue;
    }
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '%' || trimmed == "---") continue;
    const std::size_t colon = trimmed.find(':');
    Require(colon != std::string::npos, where,
            std::string("'").append(trimmed, 0, 40) + "' is not 'key: value'");
    const std::string key = Trim(trimmed.substr(0, colon));
    const std::string value = Trim(trimmed.substr(colon + 1));
    const bool indented = line[0] == ' ' || line[0] == '\t';
    if (indented && !matrix.empty()) {
      if (key == "data") {
        Require(!value.empty() && value[0] == '[', where,
                matrix + ": data must be a [ ... ] list");
        const std::size_t close = value.find(']');
        in_data = close == std::string::npos;
        fields["data"] = in_data ? value.substr(1) : value.substr(1, close - 1);
      } else {
        fields[key] = value;
      }
      continue;
    }
    Require(!indented, where,
            "'" + key + "' is indented outside an opencv-matrix");
    close_matrix();
    if (value == "!!opencv-matrix") {
      matrix = key;
    } else {
      out->scalars[key] = Unquoted(value);
    }
  }
  close_matrix();
}

}  // namespace

OpenCvStorage ReadOpenCvStorage(const std::filesystem::path& path,
                                int max_values) {
  const std::string where = path.string();
  Require(std::filesystem::exists(path), where, "no such file");
  const std::string text = ReadTextFile(path);
  Require(text.size() <= kMaxBytes, where,
          "larger than 1 MB: not a camera calibration file");
  for (const char c : text)
    Require(static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\r' ||
                c == '\t',
            where, "holds binary bytes: not an OpenCV FileStorage text file");
  OpenCvStorage out;
  if (text.rfind("%YAML", 0) == 0)
    ReadYaml(text, max_values, where, &out);
  else if (text.rfind("<?xml", 0) == 0)
    ReadXml(text, max_values, where, &out);
  else
    throw InputError(where +
                     ": not an OpenCV FileStorage file (no %YAML or <?xml "
                     "first line)");
  return out;
}

}  // namespace mesoscan
