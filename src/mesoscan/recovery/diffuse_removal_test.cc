#include "mesoscan/recovery/diffuse_removal.h"

#include <gtest/gtest.h>

#include "mesoscan/util/error.h"

namespace mesoscan {
namespace {

TEST(DiffuseRemovalTest, BadOptionsAreRefusedByName) {
  auto refused = [](void (*change)(DiffuseRemovalOptions*)) {
    DiffuseRemovalOptions o;
    change(&o);
    try {
      o.Check();
    } catch (const InputError& e) {
      return std::string(e.what()).find("diffuse removal") != std::string::npos;
    }
    return false;
  };
  EXPECT_NO_THROW(DiffuseRemovalOptions().Check());
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->cell_px = 0; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->grid = 1; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->quiet = 1; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->accuracy = -0.1; }));
  EXPECT_TRUE(
      refused([](DiffuseRemovalOptions* o) { o->dielectric_share = 1.5; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->lcd_falloff = -1; }));
  EXPECT_TRUE(refused([](DiffuseRemovalOptions* o) { o->consistent = 1; }));
}

TEST(DiffuseRemovalTest, HandlesComplementCodesAndPhaseModelsOnly) {
  EXPECT_TRUE(RemovesDiffuse(CreateModel(ModelType::kGrayComplements, 8, 8)));
  EXPECT_TRUE(RemovesDiffuse(CreateModel(ModelType::kXorComplements, 8, 8)));
  EXPECT_TRUE(RemovesDiffuse(CreatePhaseShiftModel({1024, 128}, 4)));
  EXPECT_FALSE(RemovesDiffuse(CreateModel(ModelType::kGray, 8, 8)));
  EXPECT_FALSE(RemovesDiffuse(CreateModel(ModelType::kSingle, 4, 4)));
}

}  // namespace
}  // namespace mesoscan
