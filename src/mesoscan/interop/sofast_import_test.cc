#include "mesoscan/interop/sofast_import.h"

#include <gtest/gtest.h>

TEST(SofastImportTest, Placeholder) {}
