#include "mesoscan/illumination/model_io.h"

#include <gtest/gtest.h>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {
namespace fs = std::filesystem;

TEST(ModelIoTest, RoundTripEveryType) {
  const auto dir = FreshTempDir("model_io");
  for (ModelType type :
       {ModelType::kSingle, ModelType::kCoded, ModelType::kCodedComplements,
        ModelType::kGray, ModelType::kGrayComplements, ModelType::kHadamard}) {
    const Model m = type == ModelType::kHadamard ? CreateModel(type, 15, 1)
                                                 : CreateModel(type, 4, 2);
    WriteModel(dir / "m.xml", m);
    const Model back = ReadModel(dir / "m.xml");
    EXPECT_EQ(back.type, m.type);
    EXPECT_EQ(back.name, m.name);
    EXPECT_EQ(back.horizontal_lights, m.horizontal_lights);
    EXPECT_EQ(back.num_patterns(), m.num_patterns());
    EXPECT_EQ(back.multiplex, m.multiplex);
    ASSERT_EQ(back.demultiplex.size(), m.demultiplex.size());
    if (m.demultiplex.size() > 0) {
      EXPECT_LT((back.demultiplex - m.demultiplex).cwiseAbs().maxCoeff(), 1e-6);
    }
    for (int p = 0; p < m.num_patterns(); p += 3)
      for (int l = 0; l < m.num_lights(); ++l)
        EXPECT_EQ(back.Weight(p, l), m.Weight(p, l));
  }
  EXPECT_NE(ReadTextFile(dir / "m.xml").find("<multiplexedilluminaton>"),
            std::string::npos);
}

TEST(ModelIoTest, MissingDemultiplexIsComputed) {
  const auto dir = FreshTempDir("model_io_nodemux");
  WriteMatrixText(dir / "s.txt",
                  CreateModel(ModelType::kCoded, 2, 2).multiplex);
  WriteTextFile(
      dir / "m.xml",
      "<?xml version=\"1.0\"?><multiplexedillumination><name>x</name>"
      "<type>CODEDILLUMINATION</type><horizontallights>2</horizontallights>"
      "<verticallights>2</verticallights><numpatterns>3</numpatterns>"
      "<multiplex>s.txt</multiplex></multiplexedillumination>");
  const Model m = ReadModel(dir / "m.xml");
  EXPECT_EQ(m.demultiplex(0, 0), -1.f);  // eq. 4.29
}

std::string Xml(const std::string& type, int h, int v, int patterns,
                const std::string& multiplex) {
  return "<?xml version=\"1.0\"?><multiplexedilluminaton><type>" + type +
         "</type><horizontallights>" + std::to_string(h) +
         "</horizontallights><verticallights>" + std::to_string(v) +
         "</verticallights><numpatterns>" + std::to_string(patterns) +
         "</numpatterns><multiplex>" + multiplex +
         "</multiplex></multiplexedilluminaton>";
}

void ExpectRejected(const fs::path& path, const std::string& fragment) {
  try {
    ReadModel(path);
    FAIL() << "accepted " << path;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(ModelIoTest, BadModelFiles) {
  const auto dir = FreshTempDir("model_io_bad");
  WriteMatrixText(dir / "s.txt",
                  CreateModel(ModelType::kCoded, 2, 2).multiplex);
  WriteTextFile(dir / "missing.xml",
                Xml("CODEDILLUMINATION", 2, 2, 3, "nope.txt"));
  ExpectRejected(dir / "missing.xml", "nope.txt");
  WriteTextFile(dir / "count.xml", Xml("CODEDILLUMINATION", 2, 2, 4, "s.txt"));
  ExpectRejected(dir / "count.xml", "numpatterns");
  WriteTextFile(dir / "lights.xml", Xml("CODEDILLUMINATION", 4, 2, 3, "s.txt"));
  ExpectRejected(dir / "lights.xml", "columns");
  WriteTextFile(dir / "type.xml", Xml("BOGUS", 2, 2, 3, "s.txt"));
  ExpectRejected(dir / "type.xml", "BOGUS");
  WriteTextFile(dir / "zero.xml", Xml("CODEDILLUMINATION", 0, 2, 3, "s.txt"));
  ExpectRejected(dir / "zero.xml", "positive");
  WriteTextFile(dir / "broken.xml", "<multiplexedilluminaton><type>");
  ExpectRejected(dir / "broken.xml", "XML");
  WriteTextFile(dir / "nan.txt", "1 1 1 1\n1 nan 0 0\n1 0 1 0\n");
  WriteTextFile(dir / "nan.xml", Xml("CODEDILLUMINATION", 2, 2, 3, "nan.txt"));
  ExpectRejected(dir / "nan.xml", "nan.txt");
  WriteTextFile(dir / "ragged.txt", "1 1 1 1\n1 1 0\n1 0 1 0\n");
  WriteTextFile(dir / "ragged.xml",
                Xml("CODEDILLUMINATION", 2, 2, 3, "ragged.txt"));
  ExpectRejected(dir / "ragged.xml", "line 2");
  // Light counts whose product no int holds, and a direction no int holds.
  WriteTextFile(dir / "huge.xml",
                Xml("SINGLE", 16000000, 16000000, 3, "s.txt"));
  ExpectRejected(dir / "huge.xml", "lights");
  WriteTextFile(dir / "direction.xml",
                "<multiplexedilluminaton><type>PHASESHIFT</type>"
                "<periods>64</periods><steps>4</steps><numpatterns>8"
                "</numpatterns><direction>1e300 1</direction>"
                "</multiplexedilluminaton>");
  ExpectRejected(dir / "direction.xml", "1 or -1");
}

}  // namespace
}  // namespace mesoscan
