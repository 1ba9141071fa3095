// Semantic pixel checks on headless (EGL surfaceless) renders, independent of the goldens:
// the renderer's camera projects the vehicle and the target to pixels, and the test looks for
// the colours that must be there.
#include <gtest/gtest.h>

#include <imgui.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <span>
#include <tuple>
#include <map>
#include <vector>
#include <memory>

#include "app/gui/app.hpp"
#include "app/gui/gl_context.hpp"
#include "app/gui/gl.hpp"
#include "app/gui/local_link.hpp"
#include "app/gui/plot.hpp"
#include "app/gui/trail.hpp"
#include "core/batch/sweep.hpp"

#include <backends/imgui_impl_opengl3.h>

using namespace sightline;
using namespace sightline::gui;

namespace {

// One EGL context for the whole binary (created once, as the app does).
class GlEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { context = std::make_unique<EglContext>(); }
  void TearDown() override { context.reset(); }
  static inline std::unique_ptr<EglContext> context;
};
[[maybe_unused]] auto* const gl_env = ::testing::AddGlobalTestEnvironment(new GlEnvironment);

constexpr int kW = 640, kH = 360;

bool near_color(const std::uint8_t* px, const float c[3], int tol) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(int(px[i]) - int(std::lround(c[i] * 255))) > tol) return false;
  return true;
}

// Some pixel within `radius` of (x, y) satisfies pred.
template <class Pred>
bool any_near(const Image& img, float x, float y, int radius, Pred pred) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int px = int(std::lround(x)) + dx, py = int(std::lround(y)) + dy;
      if (px >= 0 && py >= 0 && px < img.width && py < img.height && pred(img.at(px, py))) return true;
    }
  return false;
}

bool is_red(const std::uint8_t* p) { return p[0] > 170 && p[1] < 90 && p[2] < 90; }

struct SceneShot {
  Image img;
  Mat4f vp;
  Viewport viewport;
};

SceneShot render_scene(const Sample& s, double arc_radius, OrbitCamera cam) {
  Framebuffer fb(kW, kH);
  SceneRenderer r;
  SceneInput in;
  in.vehicle = s.x;
  in.target = s.task.target;
  in.altitude = s.task.altitude;
  in.arc_radius = arc_radius;
  in.pointing_error = s.m.e_pt;
  const Viewport vp{0, 0, kW, kH};
  cam.frame(s.task.target, s.task.altitude, arc_radius, vp.aspect());
  fb.bind();
  r.draw(in, cam, vp, kH);
  return {fb.read(), r.view_projection(), vp};
}

// The orbit scene of `sim` with other vehicles around it (--connect with a fleet).
SceneShot render_with_others(const Simulation& sim, const Scenario& s, std::span<const OtherVehicle> others,
                             OrbitCamera cam) {
  Framebuffer fb(kW, kH);
  SceneRenderer r;
  SceneInput in;
  in.vehicle = sim.state();
  in.target = s.task.target;
  in.altitude = s.task.altitude;
  in.arc_radius = 0.9;
  in.others = others;
  const Viewport vp{0, 0, kW, kH};
  cam.frame(s.task.target, s.task.altitude, 0.9, vp.aspect());
  fb.bind();
  r.draw(in, cam, vp, kH);
  return SceneShot{fb.read(), r.view_projection(), vp};
}

}  // namespace

TEST(SceneRender, B1IsRedFromTheVehicleTowardTheTarget) {
  const Scenario s = load_scenario("orbit");
  Simulation sim(s);
  for (int yaw : {-55, 30, 120}) {  // a few camera azimuths, so it is not one lucky view
    OrbitCamera cam;
    cam.yaw_deg = float(yaw);
    const SceneShot shot = render_scene(sim.sample(), 0.9, cam);
    const Vec3f p = sim.state().p.cast<float>();
    const Vec3f t = s.task.target.cast<float>();
    const Vec3f b1 = (sim.state().q.toRotationMatrix().col(0)).cast<float>();
    ASSERT_LT((b1 - (t - p).normalized()).norm(), 1e-6f) << "orbit start: b1 on the target";
    int red = 0, checked = 0;
    // Beyond the body and rotors (> 0.22 m), up to the tip of the drawn axis.
    for (float d = 0.24f; d <= kAxisLength - 0.02f; d += 0.02f) {
      const auto px = project(shot.vp, shot.viewport, p + d * b1);
      ASSERT_TRUE(px.has_value());
      ++checked;
      red += any_near(shot.img, px->x(), px->y(), 1, is_red);
    }
    EXPECT_GE(red, checked - 1) << "yaw " << yaw << ": red pixels along b1 " << red << "/" << checked;
    // And the segment from the vehicle away from the target is not red (b1 points the right way).
    int wrong = 0;
    for (float d = 0.24f; d <= kAxisLength - 0.02f; d += 0.02f) {
      const auto px = project(shot.vp, shot.viewport, p - d * b1);
      wrong += px && any_near(shot.img, px->x(), px->y(), 0, is_red);
    }
    EXPECT_LE(wrong, 1) << "yaw " << yaw;
  }
}

// --connect with a fleet: another vehicle is drawn where it is, with its b1 and its own trail.
TEST(SceneRender, OtherVehiclesAreDrawnWithTheirTrails) {
  const Scenario s = load_scenario("orbit");
  Simulation sim(s);
  State other = sim.state();
  other.p = Vec3(-0.9, 0.0, s.task.altitude);  // across the target from the followed one
  other.q = Quat(Eigen::AngleAxisd(0.0, Vec3::UnitZ()));  // b1 = +x: toward the target
  std::vector<Vec3f> trail;
  for (int i = 0; i < 40; ++i) {
    const float a = float(M_PI) + 0.02f * float(i - 40);
    trail.push_back(Vec3f(0.9f * std::cos(a), 0.9f * std::sin(a), float(s.task.altitude) + 0.15f));
  }
  const OtherVehicle others[] = {{other, trail, {}}};
  const auto shoot = [&](bool with_others) {
    return render_with_others(sim, s, with_others ? std::span<const OtherVehicle>(others) : std::span<const OtherVehicle>(),
                              OrbitCamera{});
  };
  const SceneShot with = shoot(true), without = shoot(false);
  const auto greenish = [](const std::uint8_t* p) { return p[1] > p[0] + 15 && p[1] > p[2] + 5 && p[1] > 60; };
  int on_trail = 0, before = 0;
  for (std::size_t i = 20; i < trail.size(); i += 4) {  // the newer half (the trail fades toward its oldest)
    const auto px = project(with.vp, with.viewport, trail[i]);
    ASSERT_TRUE(px.has_value());
    on_trail += any_near(with.img, px->x(), px->y(), 1, greenish);
    before += any_near(without.img, px->x(), px->y(), 1, greenish);
  }
  EXPECT_GE(on_trail, 4) << "the other vehicle's trail is not drawn";
  EXPECT_EQ(before, 0) << "the trail colour was there without the other vehicle";
  // Its b1, reddish, from the body toward the target.
  const Vec3f p = other.p.cast<float>();
  int red = 0;
  for (float d = 0.26f; d <= kAxisLength - 0.04f; d += 0.03f) {
    const auto px = project(with.vp, with.viewport, p + d * Vec3f::UnitX());
    red += px && any_near(with.img, px->x(), px->y(), 1, [](const std::uint8_t* c) { return c[0] > 120 && c[0] > c[1] + 50; });
  }
  EXPECT_GE(red, 3) << "the other vehicle's b1 is not drawn";
}

// A viewer that missed samples drew a chord across the orbit from the last point before the
// hole to the first after it. With the hole marked, nothing is drawn across it.
TEST(SceneRender, AHoleInATrailIsNotDrawnAsAChord) {
  const Scenario s = load_scenario("orbit");
  Simulation sim(s);
  State other = sim.state();
  other.p = Vec3(0.0, -0.9, s.task.altitude);
  std::vector<Vec3f> trail;
  std::vector<std::uint8_t> breaks;
  Trail t(200, 0.0);
  // Two arcs of a 0.9 m circle (0 .. 2 rad and 3.2 .. 3.6 rad); the samples between them never
  // arrived. (The hole sits near the newest end: the trail fades toward its oldest point.)
  for (int i = 0; i <= 60; ++i) {
    const bool second = i > 50;
    const double a = second ? 3.2 + 0.04 * (i - 51) : 0.04 * i;
    t.push(0.01 * i, Vec3(0.9 * std::cos(a), 0.9 * std::sin(a), s.task.altitude + 0.15), i == 51);
  }
  trail.assign(t.ordered().begin(), t.ordered().end());
  breaks.assign(t.breaks().begin(), t.breaks().end());
  ASSERT_EQ(std::count(breaks.begin(), breaks.end(), 1), 1);
  ASSERT_EQ(breaks[51], 1);
  // 0: no trail at all, 1: the trail without its hole marked, 2: with the hole marked.
  const auto shoot = [&](int variant) {
    const std::span<const Vec3f> points = variant == 0 ? std::span<const Vec3f>() : std::span<const Vec3f>(trail);
    const OtherVehicle others[] = {
        {other, points, variant == 2 ? std::span<const std::uint8_t>(breaks) : std::span<const std::uint8_t>()}};
    OrbitCamera cam;
    cam.pitch_deg = 80;  // from above: the chord lies inside the circle, apart from the arcs
    return render_with_others(sim, s, others, cam);
  };
  const SceneShot bare = shoot(0);
  // Points along the middle of the chord from point 50 to 51 where the picture differs from
  // the one without any trail.
  const auto on_chord = [&](const SceneShot& shot) {
    int n = 0;
    for (float f = 0.3f; f <= 0.7f; f += 0.1f) {
      const auto px = project(shot.vp, shot.viewport, (1 - f) * trail[50] + f * trail[51]);
      if (!px) continue;
      bool differs = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = int(std::lround(px->x())) + dx, y = int(std::lround(px->y())) + dy;
          const std::uint8_t *a = shot.img.at(x, y), *b = bare.img.at(x, y);
          differs = differs || std::abs(int(a[0]) - b[0]) + std::abs(int(a[1]) - b[1]) + std::abs(int(a[2]) - b[2]) > 30;
        }
      n += differs;
    }
    return n;
  };
  EXPECT_GE(on_chord(shoot(1)), 4) << "without the hole marked the chord is drawn (the test sees it)";
  EXPECT_EQ(on_chord(shoot(2)), 0) << "a hole in the trail was drawn as a chord";
}

TEST(SceneRender, ArcAndAltitudePlaneAreVisible) {
  const Scenario s = load_scenario("orbit");
  Simulation sim(s);
  const SceneShot shot = render_scene(sim.sample(), 0.9, OrbitCamera{});
  // The arc: cyan pixels at its projected points, around the whole circle.
  int on_arc = 0, n = 0;
  for (int i = 0; i < 36; ++i) {
    const double a = 2 * M_PI * i / 36;
    const Vec3f q(float(0.9 * std::cos(a)), float(0.9 * std::sin(a)), float(s.task.altitude));
    const auto px = project(shot.vp, shot.viewport, q);
    ASSERT_TRUE(px.has_value());
    ++n;
    on_arc += any_near(shot.img, px->x(), px->y(), 1, [](const std::uint8_t* p) { return near_color(p, colors::arc, 40); });
  }
  EXPECT_GE(on_arc, n - 4) << on_arc << "/" << n;  // the vehicle may hide a few
  // The plane: inside it (between arc and corner), bluer and brighter than the background.
  int tinted = 0;
  for (const Vec3f& q : {Vec3f(1.15f, 1.15f, 0.58f), Vec3f(-1.15f, 1.15f, 0.58f), Vec3f(-1.15f, -1.15f, 0.58f)}) {
    const auto px = project(shot.vp, shot.viewport, q);
    ASSERT_TRUE(px.has_value());
    const std::uint8_t* p = shot.img.at(int(px->x()), int(px->y()));
    const int bg_b = int(colors::background[2] * 255);
    tinted += p[2] > bg_b + 12 && p[2] > p[0] + 20;
  }
  EXPECT_EQ(tinted, 3);
}

namespace {

// A full GUI frame (panels, plots, banner) through the same code as `sightline --headless`.
struct Gui {
  explicit Gui(const Scenario& s) : ui(nullptr, 13.0f), fb(kW, kH), link(s, 1.0 / 60) {
    AppConfig c;
    c.scenario = s;
    c.scenario_label = s.name;
    c.deterministic = true;
    app = std::make_unique<GuiApp>(link, c);
  }
  void frames(int n) {
    for (int i = 0; i < n; ++i) {
      ui.new_frame(kW, kH, 1.0 / 60, true);
      app->frame(fb);
    }
  }
  UiContext ui;
  Framebuffer fb;
  SteppedLink link;
  std::unique_ptr<GuiApp> app;
};

int count_in(const Image& img, const PlotResult& r, ImU32 color, int tol) {
  const float c[3] = {float((color >> IM_COL32_R_SHIFT) & 0xFF) / 255, float((color >> IM_COL32_G_SHIFT) & 0xFF) / 255,
                      float((color >> IM_COL32_B_SHIFT) & 0xFF) / 255};
  int n = 0;
  for (int y = int(r.frame_min.y) + 1; y < int(r.frame_max.y) - 1; ++y)
    for (int x = int(r.frame_min.x) + 1; x < int(r.frame_max.x) - 1; ++x) n += near_color(img.at(x, y), c, tol);
  return n;
}

}  // namespace

TEST(GuiFrame, PlotsContainTheirCurves) {
  Scenario s = load_scenario("vertical-kick");
  s.gains.k_z = 5;
  Gui g(s);
  g.frames(60);
  const Image img = g.fb.read();
  const FrameReport& rep = g.app->report();
  for (std::size_t i = 0; i < 5; ++i) {
    const PlotResult& p = rep.plots[i];
    EXPECT_GT(p.frame_max.x - p.frame_min.x, 50.0f);
    EXPECT_GT(p.frame_max.y - p.frame_min.y, 20.0f);
    EXPECT_GT(p.points_drawn, 20);
  }
  EXPECT_EQ(rep.plots[5].points_drawn, 0) << "calm air and no estimate: no wind plot";
  // Thrust (orange), mu_z (light blue) and |e3'b3| (violet) are drawn inside their frames.
  EXPECT_GT(count_in(img, rep.plots[2], IM_COL32(255, 170, 80, 255), 40), 20);
  EXPECT_GT(count_in(img, rep.plots[1], IM_COL32(90, 200, 255, 255), 40), 20);
  EXPECT_GT(count_in(img, rep.plots[4], IM_COL32(200, 160, 255, 255), 40), 20);
  // The mu_z curve decays: its first visible value is far above the last (k_z = 5 damping).
  const History& h = g.app->history();
  EXPECT_GT(std::abs(h.value(kMuZ, 0)), 10 * std::abs(h.value(kMuZ, h.size() - 1)));
  EXPECT_FALSE(rep.banner);
}

// The done-when of the vnhc-station issue, in the GUI's own frames: in the README's steady wind
// the wind plot shows the estimate (full red) on the true wind, the status line quiet; in a wind
// too strong to hold the status line says so.
TEST(GuiFrame, TheWindPlotShowsTheEstimateMeetingTheTrueWind) {
  Scenario s = load_scenario("orbit");
  choose_law(s, LawKind::VnhcStation);
  s.disturbance.wind = Vec3(0.3, 0, 0);
  {
    Gui g(s);
    g.frames(90);  // 1.5 s of sim time
    const Image img = g.fb.read();
    const FrameReport& rep = g.app->report();
    const PlotResult& wind = rep.plots[5];
    EXPECT_GT(wind.frame_max.y - wind.frame_min.y, 12.0f);  // six plots share 360 px here
    EXPECT_GT(wind.points_drawn, 20);
    EXPECT_GT(count_in(img, wind, IM_COL32(255, 70, 70, 255), 40), 20);  // the x estimate's curve
    const History& h = g.app->history();
    EXPECT_NEAR(h.value(kWindX, h.size() - 1), 0.3f, 1e-6f);
    EXPECT_NEAR(h.value(kWindEstX, h.size() - 1), 0.3f, 1e-4f) << "the estimate meets the true wind";
    EXPECT_LT(h.value(kEpt, h.size() - 1), 1e-7f);
    EXPECT_EQ(rep.law_limits, kLawWithinLimits);
  }  // one GUI (one ImGui backend) at a time

  Scenario storm = s;
  storm.disturbance.wind = Vec3(7.0, 0, 0);  // past m g z0/r0 and the estimate's bound
  Gui g2(storm);
  g2.frames(60);
  EXPECT_NE(g2.app->report().law_limits & kEstimateClipped, 0u);
}

namespace {

// Draws one plot of `h` (10 s window, 300 px high) into a frame of its own, as the app does
// (three frames: ImGui lays out late); returns the picture and what the widget reported.
std::pair<Image, PlotResult> render_plot(UiContext& ui, const History& h, std::span<const PlotSeries> series,
                                         double min_span = 0) {
  Framebuffer fb(kW, kH);
  PlotResult r;
  for (int frame = 0; frame < 3; ++frame) {
    ui.new_frame(kW, kH, 1.0 / 60, true);
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(float(kW), float(kH)));
    ImGui::Begin("plot", nullptr, ImGuiWindowFlags_NoDecoration);
    PlotOptions o;
    o.t_end = 10.0;
    o.window = 10.0;
    o.height = 300;
    if (min_span > 0) o.min_span = min_span;
    r = plot_widget("plot", h, series, {}, o);
    ImGui::End();
    fb.bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  return {fb.read(), r};
}

}  // namespace

// Bug: the min/max decimation emitted coincident points and ImGui's thick polyline drew each
// (nearly) zero-length segment as a spike, so a constant signal showed vertical ticks. A signal
// that is constant but for its last bits (tau2 at 13 N m, as in a live run) must draw a flat line.
TEST(PlotWidget, AConstantSignalDrawsAFlatLine) {
  UiContext ui(nullptr, 13.0f);
  History h(60000);
  Sample s;
  for (int i = 0; i <= 10000; ++i) {  // 10 s at 1 kHz into a ~500-pixel plot: decimated
    s.t = 0.001 * i;
    s.u.tau.y() = i % 3 == 0 ? 13.0 : std::nextafter(13.0f, 14.0f);
    h.push(s);
  }
  const ImU32 color = IM_COL32(80, 220, 120, 255);
  const PlotSeries series[] = {{"tau2", kTau2, color}};
  // min_span: a y range set by a livelier curve, so the last-bit steps are far below a pixel.
  const auto [img, r] = render_plot(ui, h, series, 20);
  // A flat line looks the same in every pixel column: the same rows, the same shades. Spikes
  // and the jagged pattern they make change the profile from column to column.
  std::map<std::vector<int>, int> profiles;
  int columns = 0;
  for (int x = int(r.frame_min.x) + 4; x < int(r.frame_max.x) - 4; ++x, ++columns) {
    std::vector<int> profile;  // (row, green level / 16) of every pixel the curve touches
    for (int y = int(r.frame_min.y) + 1; y < int(r.frame_max.y) - 1; ++y) {
      const std::uint8_t* p = img.at(x, y);
      if (p[1] > 60 && p[1] > p[0] + 30) profile.insert(profile.end(), {y, p[1] / 16});
    }
    ++profiles[profile];
  }
  int most = 0;
  for (const auto& [profile, n] : profiles) most = std::max(most, n);
  ASSERT_GT(columns, 400);
  EXPECT_GE(most, columns * 95 / 100) << profiles.size() << " different column profiles";
}

// Samples that never arrived (4 s .. 6 s here) are a hole in the curve, not a line across it.
TEST(PlotWidget, MissingSamplesAreAHoleNotALine) {
  UiContext ui(nullptr, 13.0f);
  const auto draw = [&](bool mark_gap) {
    History h(60000);
    Sample s;
    for (int i = 0; i <= 10000; ++i) {
      if (i > 4000 && i < 6000) continue;
      s.t = 0.001 * i;
      s.u.tau.y() = 13.0;
      h.push(s, mark_gap && i == 6000);
    }
    const PlotSeries series[] = {{"tau2", kTau2, IM_COL32(80, 220, 120, 255)}};
    const auto [img, r] = render_plot(ui, h, series);
    // Columns with curve pixels, inside the hole (4.2 .. 5.8 s) and outside it.
    int inside = 0, outside = 0, outside_columns = 0;
    const float x0 = r.frame_min.x, w = r.frame_max.x - r.frame_min.x;
    for (int x = int(x0) + 4; x < int(r.frame_max.x) - 4; ++x) {
      const double t = 10.0 * (x - x0) / w;
      bool curve = false;
      for (int y = int(r.frame_min.y) + 1; y < int(r.frame_max.y) - 1 && !curve; ++y) {
        const std::uint8_t* p = img.at(x, y);
        curve = p[1] > 60 && p[1] > p[0] + 30;
      }
      if (t > 4.2 && t < 5.8) inside += curve;
      if (t < 3.8 || t > 6.2) outside += curve, ++outside_columns;
    }
    return std::make_tuple(inside, outside, outside_columns, r.gaps);
  };
  const auto [in_line, out_line, cols_line, gaps_line] = draw(false);
  EXPECT_GT(in_line, 20) << "unmarked, the curve runs across the hole (the test sees a line)";
  EXPECT_EQ(gaps_line, 0);
  const auto [in_hole, out_hole, cols_hole, gaps_hole] = draw(true);
  EXPECT_EQ(in_hole, 0) << "the hole was drawn as a line";
  EXPECT_GE(out_hole, cols_hole * 95 / 100) << "the curve around the hole is missing";
  EXPECT_EQ(gaps_hole, 1);
}

TEST(GuiFrame, BannerWhenTheRunLeavesTheRegularSet) {
  const Scenario s = load_scenario(std::string(SIGHTLINE_SOURCE_DIR) + "/scenarios/collision.yaml");
  Gui g(s);
  g.frames(30);
  EXPECT_FALSE(g.app->report().banner);
  g.frames(90);  // rho -> 0 after about 1 s
  const FrameReport& rep = g.app->report();
  ASSERT_TRUE(rep.latest.has_value());
  EXPECT_FALSE(rep.latest->regular());
  EXPECT_TRUE(rep.latest->regularity & kRhoLow);
  EXPECT_TRUE(rep.banner);
  // The banner's dark red fills the top of the viewport.
  const Image img = g.fb.read();
  const Viewport& vp = rep.viewport;
  int red = 0;
  for (int x = vp.x + 20; x < vp.x + vp.width - 20; ++x) {
    const std::uint8_t* p = img.at(x, vp.y + 14);
    red += p[0] > 110 && p[1] < 50 && p[2] < 50;
  }
  EXPECT_GT(red, (vp.width - 40) * 3 / 4);
}

TEST(GuiFrame, SameInputsSameBytes) {
  const Scenario s = load_scenario("orbit");
  Image a, b;
  {
    Gui g(s);
    g.frames(20);
    a = g.fb.read();
  }
  {
    Gui g(s);
    g.frames(20);
    b = g.fb.read();
  }
  EXPECT_TRUE(a.rgba == b.rgba);
}

TEST(GuiFrame, HoverReadOutAndCameraGestures) {
  const Scenario s = load_scenario("orbit");
  Gui g(s);
  g.frames(30);
  // Hover the thrust plot: the widget reports it and draws its read-out tooltip.
  const PlotResult thrust = g.app->report().plots[2];
  UiContext::Pointer p;
  p.x = thrust.frame_min.x + 0.3f * (thrust.frame_max.x - thrust.frame_min.x);
  p.y = 0.5f * (thrust.frame_min.y + thrust.frame_max.y);
  for (int i = 0; i < 3; ++i) {
    g.ui.new_frame(kW, kH, 1.0 / 60, true, &p);
    g.app->frame(g.fb);
  }
  EXPECT_TRUE(g.app->report().plots[2].hovered);
  EXPECT_FALSE(g.app->report().plots[0].hovered);

  // Drag in the 3D view: the camera turns. Scroll: it zooms in.
  const Viewport vp = g.app->report().viewport;
  const float yaw0 = g.app->camera().yaw_deg, dist0 = g.app->camera().distance;
  p.x = float(vp.x + vp.width / 2);
  p.y = float(vp.y + vp.height / 2);
  g.ui.new_frame(kW, kH, 1.0 / 60, true, &p);  // move there first, then press
  g.app->frame(g.fb);
  p.left = true;
  for (int i = 0; i < 6; ++i) {
    g.ui.new_frame(kW, kH, 1.0 / 60, true, &p);
    g.app->frame(g.fb);
    p.x += 10;
  }
  p.left = false;
  EXPECT_LT(g.app->camera().yaw_deg, yaw0 - 5.0f);
  p.wheel = 2;
  g.ui.new_frame(kW, kH, 1.0 / 60, true, &p);
  g.app->frame(g.fb);
  EXPECT_LT(g.app->camera().distance, dist0 * 0.9f);
}

namespace {

// A sweep written as sightline-sweep writes it: spec.yaml and runs.csv in one folder.
std::string write_sweep(const std::string& name, const std::string& spec_yaml) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const SweepSpec spec = parse_sweep_spec(spec_yaml, (dir / "spec.yaml").string());
  std::ofstream(dir / "spec.yaml") << spec_yaml;
  std::ofstream csv(dir / "runs.csv");
  csv << sweep_csv_header(spec) << "\n";
  for (const SweepRun& r : build_sweep_runs(spec)) csv << sweep_csv_row(r.values, summarize_scenario(r.scenario, {})) << "\n";
  return (dir / "runs.csv").string();
}

}  // namespace

TEST(GuiFrame, ASweepMapCellFliesItsRun) {
  const std::string csv = write_sweep("sightline-gui-sweep",
                                      "base: vertical-kick\nduration: 3\naxes:\n  law: [vnhc, vnhc-attract]\n"
                                      "  gains.k_z: [1, 4]\n  initial.orbit.vertical_speed: [0.1, 0.3, 0.5]\n");
  const Scenario s = load_scenario("orbit");
  UiContext ui(nullptr, 13.0f);
  Framebuffer fb(kW, kH);
  SteppedLink link(s, 1.0 / 60);
  AppConfig c;
  c.scenario = s;
  c.scenario_label = s.name;
  c.deterministic = true;
  c.sweep_csv = csv;
  GuiApp app(link, c);
  const auto frames = [&](int n) {
    for (int i = 0; i < n; ++i) {
      ui.new_frame(kW, kH, 1.0 / 60, true);
      app.frame(fb);
    }
  };
  frames(3);
  EXPECT_EQ(app.sweep_error(), "");
  EXPECT_EQ(app.report().sweep_cells, 2 * 2) << "law x k_z, the kick held at its first value";
  // Row 8 = 1 * 6 + 0 * 3 + 2: vnhc-attract, k_z 1, kick 0.5 m/s (the first axis slowest).
  app.fly_sweep_row(8);
  frames(2);
  const FrameReport& rep = app.report();
  ASSERT_TRUE(rep.latest.has_value());
  EXPECT_EQ(rep.latest->law, LawKind::VnhcAttract);
  EXPECT_EQ(rep.latest->gains.k_z, 1.0);
  EXPECT_LT(rep.latest->t, 0.1) << "the run starts over";
  // The kick's 0.5 m/s, decaying under vnhc-attract but not gone within 2 frames.
  EXPECT_GT(rep.latest->x.v.z(), 0.3);
}

TEST(GuiFrame, ASweepFromAnotherVersionIsRefusedWithAReason) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("sightline-gui-badsweep" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "runs.csv") << "law,regular,exit_time\nvnhc,1,\n";
  Gui g(load_scenario("orbit"));
  AppConfig c;
  c.scenario = load_scenario("orbit");
  c.deterministic = true;
  c.sweep_csv = (dir / "runs.csv").string();
  GuiApp app(g.link, c);
  for (int i = 0; i < 3; ++i) {
    g.ui.new_frame(kW, kH, 1.0 / 60, true);
    app.frame(g.fb);
  }
  EXPECT_NE(app.sweep_error().find("no 'exit_monitor' column"), std::string::npos) << app.sweep_error();
  EXPECT_EQ(app.report().sweep_cells, 0);
  EXPECT_TRUE(app.report().latest.has_value()) << "the sim flies on";
}
