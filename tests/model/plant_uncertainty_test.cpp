// Plant-parameter uncertainty (model/plant_uncertainty.hpp): what each name varies, the factors'
// range and spread, their independence of the other parameters drawn, the streams, and the drawn
// grid (sim/siso_draw.hpp). The draws themselves are rebuilt bit for bit by a second
// implementation in tests/cli/cli_plant_robust_test.cpp (tests/independent/plant_draw.py).
#include <gtest/gtest.h>

#include <cmath>

#include "fopid/model/plant_expression.hpp"
#include "fopid/model/plant_uncertainty.hpp"
#include "fopid/sim/siso_draw.hpp"
#include "fopid/support/errors.hpp"

namespace fopid {
namespace {

TransferFunction plant(const std::string& text) { return parse_transfer_function(text, "test"); }

DrawKey key(std::uint64_t index, DrawStream stream = DrawStream::training) { return {5, stream, index}; }

TEST(PlantUncertainty, EachNameVariesItsOwnPartOfThePlant) {
  const TransferFunction g = plant("2*exp(-0.5*s)/(3*s^0.5+1)");
  const TransferFunction k = draw_plant(parse_plant_uncertainty("K=0.3", g, "u"), g, key(0)).transfer;
  const double f = draw_plant(parse_plant_uncertainty("K=0.3", g, "u"), g, key(0)).factors[0];
  EXPECT_EQ(k.numerator[0].coefficient, 2 * f);
  EXPECT_EQ(k.denominator, g.denominator);
  EXPECT_EQ(k.delay_s, g.delay_s);
  const PlantDraw lag = draw_plant(parse_plant_uncertainty("T=0.3,alpha=0.2,L=0.1", g, "u"), g, key(1));
  for (std::size_t i = 0; i < 2; ++i) {
    if (g.denominator[i].exponent == 0) {
      EXPECT_EQ(lag.transfer.denominator[i], g.denominator[i]);  // the constant stays
    } else {
      EXPECT_EQ(lag.transfer.denominator[i].coefficient, 3 * lag.factors[0]);
      EXPECT_EQ(lag.transfer.denominator[i].exponent, 0.5 * lag.factors[1]);
    }
  }
  EXPECT_EQ(lag.transfer.delay_s, 0.5 * lag.factors[2]);
  EXPECT_EQ(lag.transfer.numerator, g.numerator);
}

TEST(PlantUncertainty, FactorsAreUniformOnTheirRangeAndIndependentOfTheOtherNames) {
  const TransferFunction g = plant("exp(-1*s)/(s+1)");
  const PlantUncertainty one = parse_plant_uncertainty("K=0.2", g, "u");
  const PlantUncertainty three = parse_plant_uncertainty("T=0.1,K=0.2,L=0.3", g, "u");
  double sum = 0, sum_sq = 0;
  const int n = 4000;
  for (int d = 0; d < n; ++d) {
    const double f = draw_plant(one, g, key(d)).factors[0];
    ASSERT_GE(f, 0.8);
    ASSERT_LE(f, 1.2);
    EXPECT_EQ(draw_plant(three, g, key(d)).factors[1], f);  // K's factor whatever else is drawn
    sum += f;
    sum_sq += (f - 1) * (f - 1);
  }
  // Uniform on [0.8, 1.2]: mean 1, variance 0.4²/12; 4000 draws put the sample mean within 4 σ/√n.
  EXPECT_NEAR(sum / n, 1.0, 4 * 0.4 / std::sqrt(12.0 * n));
  EXPECT_NEAR(sum_sq / n, 0.16 / 12, 0.1 * 0.16 / 12);
  // The validation stream is another stream.
  EXPECT_NE(draw_plant(one, g, key(0, DrawStream::validation)).factors[0], draw_plant(one, g, key(0)).factors[0]);
}

TEST(PlantUncertainty, TermNamesFollowTheTermLists) {
  const TransferFunction g = plant("(2*s+3)/(s^2+4*s+5)");
  const PlantDraw d = draw_plant(parse_plant_uncertainty("a0=0.1,b1=0.2", g, "u"), g, key(2));
  EXPECT_EQ(d.transfer.denominator[0].coefficient, g.denominator[0].coefficient * d.factors[0]);
  EXPECT_EQ(d.transfer.numerator[1].coefficient, g.numerator[1].coefficient * d.factors[1]);
  EXPECT_EQ(d.transfer.denominator[1], g.denominator[1]);
  EXPECT_EQ(d.transfer.numerator[0], g.numerator[0]);
  EXPECT_EQ(parse_plant_uncertainty("a0=0.1,b1=0.2", g, "u").to_string(), "a0=0.1,b1=0.2");
}

TEST(PlantUncertainty, ADrawKeepsTheHorizonAndMakesItsDeadTimeWholeSteps) {
  const TransferFunction g = plant("exp(-1*s)/(s+1)");
  const SisoTiming nominal = siso_timing(g);
  // Untouched dead time: the nominal grid exactly.
  const SisoDrawGrid grid{20 * plant_time_scale_s(g), std::nullopt};
  const TransferFunction k = draw_plant(parse_plant_uncertainty("K=0.2", g, "u"), g, key(0)).transfer;
  EXPECT_EQ(drawn_siso_timing(k, grid).sample_time_s, nominal.sample_time_s);
  EXPECT_EQ(drawn_siso_timing(k, grid).steps, nominal.steps);
  for (int d = 0; d < 20; ++d) {
    const TransferFunction l = draw_plant(parse_plant_uncertainty("L=0.3", g, "u"), g, key(d)).transfer;
    const SisoTiming t = drawn_siso_timing(l, grid);
    const double m = l.delay_s / t.sample_time_s;
    EXPECT_NEAR(m, std::round(m), 1e-9 * m);
    EXPECT_GE(t.horizon_s(), grid.horizon_s * (1 - 1e-12));
    EXPECT_LT(t.horizon_s(), grid.horizon_s + t.sample_time_s);
    // A given step is kept as an upper bound.
    const SisoTiming given = drawn_siso_timing(l, {40, 0.01});
    EXPECT_LE(given.sample_time_s, 0.01);
    EXPECT_GT(given.sample_time_s, 0.01 * (1 - 0.01 / l.delay_s) - 1e-15);
  }
  EXPECT_EQ(drawn_siso_timing(g, {40, 0.01}).sample_time_s, 0.01);
}

TEST(PlantUncertainty, RefusalsNameTheParameterAndTheRule) {
  const TransferFunction g = plant("1/(s+1)^3");
  EXPECT_THROW(parse_plant_uncertainty("T=0.1", g, "u"), InputError);
  EXPECT_THROW(parse_plant_uncertainty("L=0.1", g, "u"), InputError);
  EXPECT_THROW(parse_plant_uncertainty("K=1", g, "u"), InputError);
  EXPECT_THROW(parse_plant_uncertainty("a4=0.1", g, "u"), InputError);
  EXPECT_NO_THROW(parse_plant_uncertainty("a3=0.1,a0=0.5,K=0.9", g, "u"));
  try {
    parse_plant_uncertainty("K=0.1,b0=0.2", g, "--uncertainty");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--uncertainty b0 = 0.2: varies the same coefficient as K; name each coefficient once");
  }
}

}  // namespace
}  // namespace fopid
