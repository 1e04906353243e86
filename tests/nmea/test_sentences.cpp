#include "bridges/nmea/sentences.hpp"

#include <gtest/gtest.h>

namespace plans::nmea {
namespace {

TEST(Sentences, TypeNames) {
  EXPECT_EQ(type_name(Payload{Gga{}}), "GGA");
  EXPECT_EQ(type_name(Payload{Rmc{}}), "RMC");
  EXPECT_EQ(type_name(Payload{Vtg{}}), "VTG");
  EXPECT_EQ(type_name(Payload{Gst{}}), "GST");
  EXPECT_EQ(type_name(Payload{Gsa{}}), "GSA");
  EXPECT_EQ(type_name(Payload{Zda{}}), "ZDA");
  EXPECT_EQ(type_name(Payload{Pltf{}}), "PLTF");
  EXPECT_EQ(type_name(Payload{Plvh{}}), "PLVH");
  EXPECT_EQ(type_name(Sentence{"GN", Rmc{}}), "RMC");
}

TEST(Sentences, TimeOfDayOfEachType) {
  Gga gga;
  EXPECT_FALSE(time_of_day_s(gga));
  gga.time_of_day_s = 1.5;
  EXPECT_EQ(time_of_day_s(gga), 1.5);
  Rmc rmc;
  rmc.time_of_day_s = 2.5;
  EXPECT_EQ(time_of_day_s(rmc), 2.5);
  Gst gst;
  gst.time_of_day_s = 3.5;
  EXPECT_EQ(time_of_day_s(gst), 3.5);
  Zda zda;
  zda.time_of_day_s = 4.5;
  EXPECT_EQ(time_of_day_s(zda), 4.5);
  Pltf pltf;
  pltf.time_of_day_s = 5.5;
  EXPECT_EQ(time_of_day_s(pltf), 5.5);
  Plvh plvh;
  plvh.time_of_day_s = 6.5;
  EXPECT_EQ(time_of_day_s(plvh), 6.5);
  EXPECT_FALSE(time_of_day_s(Vtg{}));
  EXPECT_FALSE(time_of_day_s(Gsa{}));
}

TEST(Sentences, EqualityComparesEveryField) {
  Gsa a, b;
  a.satellite_ids = {1, 2};
  b.satellite_ids = {1, 2};
  EXPECT_EQ(a, b);
  b.satellite_ids.push_back(3);
  EXPECT_NE(a, b);
  EXPECT_NE((Sentence{"GP", Gga{}}), (Sentence{"GN", Gga{}}));
  EXPECT_NE((Sentence{"GP", Gga{}}), (Sentence{"GP", Rmc{}}));
}

}  // namespace
}  // namespace plans::nmea
