#include "mesoscan/io/capture_manifest.h"

#include <nlohmann/json.hpp>

#include "mesoscan/io/json_file.h"
#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"

namespace mesoscan {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// `p` as written in a manifest in `dir`: relative to `dir`, whether the two
// were given absolute or relative to the working directory.
fs::path Relative(const fs::path& p, const fs::path& dir) {
  if (p.empty()) return p;
  return fs::absolute(p).lexically_normal().lexically_relative(
      fs::absolute(dir).lexically_normal());
}

}  // namespace

CaptureManifest ReadCaptureManifest(const fs::path& dir) {
  const fs::path path = dir / "manifest.json";
  const std::string where = path.string();
  const json j = ReadJsonFile(path);
  CaptureManifest m;
  try {
    Require(j.is_object(), where, "top level must be an object");
    m.kind = j.value("kind", "patterns");
    Require(m.kind == "patterns" || m.kind == "single", where,
            "kind must be 'patterns' or 'single', not '" + m.kind + "'");
    Require(j.contains("model"), where, "missing 'model'");
    Require(j.contains("setup"), where, "missing 'setup'");
    Require(
        j.contains("images") && j["images"].is_array() && !j["images"].empty(),
        where, "missing or empty 'images' list");
    m.model = dir / j["model"].get<std::string>();
    m.setup = dir / j["setup"].get<std::string>();
    for (const auto& image : j["images"])
      m.images.push_back(dir / image.get<std::string>());
    if (j.contains("black")) m.black = dir / j["black"].get<std::string>();
    if (j.contains("white")) m.white = dir / j["white"].get<std::string>();
    if (j.contains("mask")) m.mask = dir / j["mask"].get<std::string>();
    if (j.contains("truth")) {
      const json& t = j["truth"];
      if (t.contains("normals"))
        m.truth_normals = dir / t["normals"].get<std::string>();
      if (t.contains("sees_screen"))
        m.truth_sees_screen = dir / t["sees_screen"].get<std::string>();
    }
  } catch (const json::exception& e) {
    throw InputError(where + ": wrong field type (" + e.what() + ")");
  }
  for (const fs::path& p : m.images)
    Require(fs::exists(p), where, "lists missing image " + p.string());
  Require(m.mask.empty() || fs::exists(m.mask), where,
          "lists missing mask " + m.mask.string());
  return m;
}

void WriteCaptureManifest(const fs::path& dir, const CaptureManifest& m) {
  json j;
  j["format"] = "mesoscan-capture";
  j["version"] = 1;
  j["kind"] = m.kind;
  j["model"] = Relative(m.model, dir).generic_string();
  j["setup"] = Relative(m.setup, dir).generic_string();
  j["images"] = json::array();
  for (const fs::path& p : m.images)
    j["images"].push_back(Relative(p, dir).generic_string());
  if (!m.black.empty()) j["black"] = Relative(m.black, dir).generic_string();
  if (!m.white.empty()) j["white"] = Relative(m.white, dir).generic_string();
  if (!m.mask.empty()) j["mask"] = Relative(m.mask, dir).generic_string();
  if (!m.truth_normals.empty())
    j["truth"]["normals"] = Relative(m.truth_normals, dir).generic_string();
  if (!m.truth_sees_screen.empty())
    j["truth"]["sees_screen"] =
        Relative(m.truth_sees_screen, dir).generic_string();
  WriteTextFile(dir / "manifest.json", j.dump(2) + "\n");
}

}  // namespace mesoscan
