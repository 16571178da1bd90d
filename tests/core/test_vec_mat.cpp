#include <gtest/gtest.h>

#include "granmod/core/mat2.hpp"

using granmod::core::Mat2;
using granmod::core::Vec2;

TEST(Vec2, AlgebraAndPerp) {
  const Vec2 a{3.0, 4.0}, b{-1.0, 2.0};
  EXPECT_DOUBLE_EQ(granmod::core::norm(a), 5.0);
  EXPECT_DOUBLE_EQ(granmod::core::dot(a, b), 5.0);
  EXPECT_DOUBLE_EQ(granmod::core::cross(a, b), 10.0);
  const Vec2 t = granmod::core::perp(a);  // counter-clockwise by 90 degrees
  EXPECT_EQ(t, (Vec2{-4.0, 3.0}));
  EXPECT_DOUBLE_EQ(granmod::core::cross(a, t), 25.0);
}

TEST(Mat2, InverseProductOuter) {
  const Mat2 m{2.0, 1.0, -0.5, 3.0};
  const Mat2 p = m * m.inverse();
  EXPECT_NEAR(p.xx, 1.0, 1e-15);
  EXPECT_NEAR(p.xy, 0.0, 1e-15);
  EXPECT_NEAR(p.yx, 0.0, 1e-15);
  EXPECT_NEAR(p.yy, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(m.det(), 6.5);
  const Mat2 o = granmod::core::outer({1.0, 2.0}, {3.0, 4.0});
  EXPECT_EQ(o, (Mat2{3.0, 4.0, 6.0, 8.0}));
  EXPECT_EQ((Mat2::from_columns({1, 2}, {3, 4}) * Vec2{1, 0}), (Vec2{1, 2}));
}
