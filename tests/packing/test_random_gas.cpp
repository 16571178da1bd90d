#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/random_gas.hpp"

using namespace granmod::packing;

TEST(RandomGas, NonOverlappingAtTheRequestedAreaFraction) {
  GasParameters p;
  p.particles = 3000;
  p.area_fraction = 0.5;
  p.seed = 4;
  const Packing gas = random_gas(p);
  ASSERT_EQ(gas.particles.size(), 3000u);
  EXPECT_NEAR(area_fraction(gas), 0.5, 1e-12);
  EXPECT_EQ(find_contacts(gas).size(), 0u);
  for (std::size_t i = 0; i < gas.particles.size(); ++i) {
    EXPECT_EQ(gas.particles.id[i], static_cast<std::int64_t>(i) + 1);
  }
}

TEST(RandomGas, DeterministicForASeed) {
  GasParameters p;
  p.particles = 500;
  p.seed = 17;
  const Packing a = random_gas(p), b = random_gas(p);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  p.seed = 18;
  EXPECT_NE(random_gas(p).particles.x, a.particles.x);
}

TEST(RandomGas, ImpossibleTargetsAreRejected) {
  GasParameters p;
  p.particles = 400;
  p.area_fraction = 0.69;
  p.max_attempts = 200;
  EXPECT_THROW(random_gas(p), granmod::InputError);
  p.area_fraction = 0.9;
  EXPECT_THROW(random_gas(p), granmod::InputError);
  p.area_fraction = 0.4;
  p.particles = 3;
  EXPECT_THROW(random_gas(p), granmod::InputError);  // box too small for the disks
}

TEST(RandomGas, DiametersWhoseCellADoubleCannotHoldAreRejected) {
  GasParameters p;
  p.particles = 100;
  for (double d : {1e-300, 1e300}) {
    p.radii.mean_diameter = d;
    try {
      random_gas(p);
      ADD_FAILURE() << "mean diameter " << d << " accepted";
    } catch (const granmod::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("outside the range of a double"), std::string::npos)
          << e.what();
    }
  }
  p.radii.mean_diameter = 1e-100;  // tiny units are fine
  const granmod::packing::Packing tiny = random_gas(p);
  EXPECT_GT(tiny.cell.area(), 0.0);
}
