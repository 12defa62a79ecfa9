#include "mesoscan/io/json_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

namespace fs = std::filesystem;

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("mesoscan_json_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(JsonFileTest, ReadsADocument) {
  const nlohmann::json j =
      ReadJsonFile(Write("ok.json", R"({"a": [1, 2.5], "b": "x"})"));
  EXPECT_EQ(j["a"][1].get<double>(), 2.5);
  EXPECT_EQ(j["b"].get<std::string>(), "x");
}

TEST(JsonFileTest, SyntaxErrorNamesTheFile) {
  const fs::path p = Write("bad.json", R"({"a": [1, 2.5)");
  try {
    ReadJsonFile(p);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string() + ": not valid JSON"), std::string::npos)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(JsonFileTest, MissingFileIsAnInputError) {
  EXPECT_THROW(ReadJsonFile(fs::temp_directory_path() / "mesoscan_no.json"),
               InputError);
}

}  // namespace
}  // namespace mesoscan
