#include "mesoscan/io/npy.h"

#include <gtest/gtest.h>

#include <random>

#include "mesoscan/util/error.h"
#include "mesoscan/util/file.h"
#include "mesoscan/util/test_util.h"

namespace mesoscan {
namespace {

TEST(NpyTest, RoundTripSeededRandom) {
  const auto dir = FreshTempDir("npy");
  std::mt19937 rng(42);
  std::normal_distribution<float> dist;
  std::vector<float> values(5 * 7 * 3);
  for (float& v : values) v = dist(rng);
  WriteNpy(dir / "a.npy", {5, 7, 3}, values.data());
  const NpyArray back = ReadNpy(dir / "a.npy");
  ASSERT_EQ(back.shape, (std::vector<std::size_t>{5, 7, 3}));
  EXPECT_EQ(back.values, values);
}

// An array with a zero dimension has its shape and no values (found by the
// fuzzer: the copy of no values once went through a null pointer).
TEST(NpyTest, AnEmptyArrayHasItsShapeAndNoValues) {
  const auto dir = FreshTempDir("npy_empty");
  WriteNpy(dir / "e.npy", {0, 3}, nullptr);
  const NpyArray a = ReadNpy(dir / "e.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{0, 3}));
  EXPECT_TRUE(a.values.empty());
}

TEST(NpyTest, TruncatedFileIsAnError) {
  const auto dir = FreshTempDir("npy_trunc");
  std::vector<float> values(100, 1.f);
  WriteNpy(dir / "a.npy", {10, 10}, values.data());
  std::string bytes = ReadTextFile(dir / "a.npy");
  WriteTextFile(dir / "b.npy", bytes.substr(0, bytes.size() - 8));
  EXPECT_THROW(ReadNpy(dir / "b.npy"), InputError);
}

TEST(NpyTest, NotNpyIsAnError) {
  const auto dir = FreshTempDir("npy_bad");
  WriteTextFile(dir / "c.npy", "hello world, not numpy");
  EXPECT_THROW(ReadNpy(dir / "c.npy"), InputError);
}

// A version 1.0 .npy of `header` (the dictionary) and `data` bytes.
std::string Npy(const std::string& header, const std::string& data) {
  std::string h = header + "\n";
  std::string b = "\x93NUMPY";
  b += '\x01';
  b += '\x00';
  b += static_cast<char>(h.size() & 0xff);
  b += static_cast<char>(h.size() >> 8);
  return b + h + data;
}

std::string MessageOf(const std::filesystem::path& path) {
  try {
    ReadNpy(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NpyTest, ReadsNumpysHeadersOfEveryDtype) {
  const auto dir = FreshTempDir("npy_dtypes");
  const std::string two_u16("\x01\x00\xff\xff", 4);
  WriteTextFile(dir / "u2.npy",
                Npy("{'descr': '<u2', 'fortran_order': False, 'shape': (2,), }",
                    two_u16));
  NpyArray a = ReadNpy(dir / "u2.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{2}));
  EXPECT_EQ(a.values, (std::vector<float>{1, 65535}));
  WriteTextFile(dir / "u1.npy",
                Npy("{'descr':'|u1','fortran_order':False,'shape':(1, 3)}",
                    "\x03\x04\x05"));
  a = ReadNpy(dir / "u1.npy");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(a.values, (std::vector<float>{3, 4, 5}));
}

// What a fuzzer would try: each gets one line, none a crash or a huge
// allocation.
TEST(NpyTest, HostileHeadersAreRefused) {
  const auto dir = FreshTempDir("npy_hostile");
  const std::string f4 = "{'descr': '<f4', 'fortran_order': False, ";
  const std::pair<std::string, std::string> cases[] = {
      // Sizes whose product overflows 64 bits, and a 30-digit size.
      {f4 + "'shape': (4294967296, 4294967296, 16), }", "too many values"},
      {f4 + "'shape': (123456789012345678901234567890,), }", "too many values"},
      {f4 + "'shape': (2, x), }", "not a tuple of sizes"},
      {f4 + "'shape': 7, }", "no shape"},
      {f4 + "'shape': (3, }", "no shape"},
      {f4 + "'shape': (), }", "scalar"},
      {"{'descr': '>f4', 'fortran_order': False, 'shape': (1,), }",
       "big-endian"},
      {"{'descr': '<f4', 'fortran_order': True, 'shape': (1,), }", "Fortran"},
      {"{'descr': '<c16', 'fortran_order': False, 'shape': (1,), }",
       "unsupported dtype"},
      {"{'descr': <f4, 'shape': (1,), }", "no dtype"},
      {f4 + "'shape': (1000,), }", "truncated"},
  };
  for (const auto& [header, fragment] : cases) {
    WriteTextFile(dir / "h.npy", Npy(header, "abcd"));
    const std::string m = MessageOf(dir / "h.npy");
    EXPECT_NE(m.find(fragment), std::string::npos) << header << ": " << m;
  }
  // A header longer than NumPy's own limit (10000 bytes).
  WriteTextFile(
      dir / "long.npy",
      Npy(f4 + "'shape': (" + std::string(20000, ' ') + "1,), }", "abcd"));
  EXPECT_NE(MessageOf(dir / "long.npy").find("at most 10000"),
            std::string::npos);
}

}  // namespace
}  // namespace mesoscan
