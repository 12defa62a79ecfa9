#include "mesoscan/util/image.h"

#include <gtest/gtest.h>

namespace mesoscan {
namespace {

TEST(PlaneTest, ViewAliasesAndCloneCopies) {
  Plane<int> a(3, 2, 7);
  a(2, 1) = 9;
  PlaneView<int> v = a.View();
  EXPECT_EQ(v(2, 1), 9);
  v(0, 0) = 1;
  EXPECT_EQ(a(0, 0), 1);
  Plane<int> b = a.Clone();
  b(0, 0) = 5;
  EXPECT_EQ(a(0, 0), 1);
  EXPECT_EQ(b(2, 1), 9);
  EXPECT_EQ(b.Row(1)[2], 9);
}

}  // namespace
}  // namespace mesoscan
