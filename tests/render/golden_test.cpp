// Golden-image regression: small figures from the fixtures, compared by
// decoded pixels with tests/render/golden/*.png under kGoldenTolerance
// (support.h says why those numbers). Regenerate after an intended change:
//   SHAKEBOX_UPDATE_GOLDEN=1 ./render_tests --gtest_filter='Golden.*'
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/field.h"
#include "render/figure.h"
#include "render/schematic.h"
#include "render/snapshot.h"
#include "tests/render/fixtures.h"
#include "tests/render/support.h"

namespace shakebox::render {
namespace {

using testing::expectMatchesGolden;
using testing::render;

TEST(Golden, SnapshotBySpecies) {
  const testing::PackingFixture p = testing::makePacking();
  Canvas c(400, 300);
  drawSnapshot(c, c.bounds(), p.data(), {}, "t = 12.5 s");
  expectMatchesGolden(render(c), "snapshot_species");
}

TEST(Golden, SnapshotBySpeedWithColourBar) {
  const testing::PackingFixture p = testing::makePacking();
  Canvas c(460, 300);
  SnapshotOptions o;
  o.color = SnapshotColor::Speed;
  drawSnapshot(c, c.bounds(), p.data(), o);
  expectMatchesGolden(render(c), "snapshot_speed");
}

TEST(Golden, VelocityFieldOverFadedSnapshot) {
  const testing::PackingFixture p = testing::makePacking();
  const testing::FieldFixture f = testing::makeField();
  Axes ax;
  ax.title = "f = 2.8 Hz, with intruder";
  FieldOptions o;
  o.background = p.data();
  addVectorField(ax, f.data(), o);
  Canvas c(420, 340);
  drawAxes(c, c.bounds(), ax);
  expectMatchesGolden(render(c), "field_over_snapshot");
}

TEST(Golden, VelocityFieldsInThePapersThreeByTwo) {
  const testing::FieldFixture f = testing::makeField();
  const double shared_scale = autoArrowScale(f.data());
  Figure fig(3, 2);
  const char* frequencies[] = {"2.6", "2.8", "3.0"};
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 2; ++col) {
      // The fixture's field, weaker at the lower frequencies.
      std::vector<double> vx = f.vx_cm_per_s, vy = f.vy_cm_per_s;
      const double strength = 0.3 + 0.35 * r + 0.3 * col * (r == 1);
      for (auto& v : vx) v *= strength;
      for (auto& v : vy) v *= strength;
      Axes& ax = fig.panel(r, col);
      ax.title =
          std::string(col == 0 ? "without" : "with") + " intruder, f = " + frequencies[r] + " Hz";
      FieldOptions o;
      o.arrow_scale_s = shared_scale;  // comparable arrows in every panel
      o.reference_cm_per_s = 5.0;
      if (col == 1) o.intruder = CircleCm{15.0, 5.0, 4.0};
      addVectorField(ax, {f.x_edges_cm, f.y_edges_cm, vx, vy, f.masked}, o);
    }
  }
  fig.style.title_px = 12.0;
  fig.style.label_px = 12.0;
  fig.style.tick_px = 11.0;
  Canvas c(600, 680);
  fig.draw(c);
  expectMatchesGolden(render(c), "fields_3x2");
}

TEST(Golden, FluxProfilesInThreePanels) {
  Figure fig(3, 1);
  const char* frequencies[] = {"2.6", "2.8", "3.0"};
  for (int r = 0; r < 3; ++r) {
    Axes& ax = fig.panel(r, 0);
    ax.title = std::string("f = ") + frequencies[r] + " Hz";
    ax.x.label = "D (cm)";
    ax.y.label = "\u03a6 (particles period^{-1})";
    ax.x.min = 0.0;
    std::vector<double> d, without, with, err;
    for (int i = 0; i <= 40; ++i) {
      const double x = 55.0 * i / 40.0;
      d.push_back(x);
      const double s = std::sin(M_PI * x / 55.0);
      without.push_back((0.1 + 0.6 * r) * s * std::exp(-x / 40.0));
      with.push_back((0.1 + 0.6 * r + (r == 1 ? 0.6 : 0.0)) * s);
      err.push_back(0.04 + 0.02 * std::fabs(std::sin(1.3 * i)));
    }
    Series& a = ax.plot(d, without, "without intruder");
    a.y_err = err;
    Series& b = ax.plot(d, with, "with intruder");
    b.y_err = err;
    b.error_style = ErrorStyle::Bars;
    b.marker = Marker::Circle;
    b.marker_size_px = 4.0;
    ax.ref_lines.push_back({});
  }
  Canvas c(480, 760);
  fig.draw(c);
  expectMatchesGolden(render(c), "flux_3x1");
}

TEST(Golden, FluxSchematic) {
  Axes ax;
  addFluxSchematic(ax);
  Canvas c(360, 400);
  drawAxes(c, c.bounds(), ax);
  expectMatchesGolden(render(c), "schematic");
}

TEST(Golden, CanvasPrimitives) {
  Canvas c(240, 160);
  c.fillRect({8, 8, 60, 30}, Color::hex("#0072b2"));
  c.disk({110, 28}, 20.0, Color::hex("#e69f00"), colors::kBlack, 2.0);
  c.fillDisk({150, 20}, 2.5, colors::kBlack);
  std::vector<Point> star;
  for (int i = 0; i < 5; ++i) {
    const double t = -M_PI / 2 + i * 4.0 * M_PI / 5.0;
    star.push_back({200.0 + 28.0 * std::cos(t), 32.0 + 28.0 * std::sin(t)});
  }
  c.fillPolygon(star, Color::hex("#009e73").withAlpha(0.8f));
  const Dash dashes[] = {Dash::none(), Dash::dashed(2.0), Dash::dotted(2.0), Dash::dashDot(2.0)};
  for (int i = 0; i < 4; ++i) {
    c.line({10.0, 70.0 + 10.0 * i}, {150.0, 64.0 + 10.0 * i},
           {seriesColor(std::size_t(i)), 2.0, dashes[i], LineCap::Round});
  }
  c.arrow({170, 110}, {225, 70}, {});
  c.text({120, 150}, "\u03a6(D), j_{centre}, cm s^{-1}",
         {13.0, colors::kBlack, HAlign::Center, VAlign::Bottom});
  c.text({228, 150}, "y (cm)", {11.0, colors::kBlack, HAlign::Left, VAlign::Bottom, 90.0});
  expectMatchesGolden(render(c), "primitives");
}

}  // namespace
}  // namespace shakebox::render
