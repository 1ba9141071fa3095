// GUI budget (DESIGN.md Sec. 4): headless frame time at 1280x720 with 60 s of 1 kHz history in
// the plots (median and p99 over many frames), and the wall time of a whole headless screenshot
// run of the `sightline` binary. Prints a small table; numbers go into docs/gui.md.
//   gui_frame_bench [--frames N] [--size WxH] [--runs N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/gui/app.hpp"
#include "app/gui/gl.hpp"
#include "app/gui/gl_context.hpp"
#include "app/gui/local_link.hpp"

using namespace sightline;
using namespace sightline::gui;
using Clock = std::chrono::steady_clock;

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 300, width = 1280, height = 720, runs = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::atoi(argv[i + 1]);
    if (a == "--runs") runs = std::atoi(argv[i + 1]);
    if (a == "--size") std::sscanf(argv[i + 1], "%dx%d", &width, &height);
  }

  Scenario s = load_scenario("orbit");
  s.gains = Gains{1.0, 1.0, 1.0};
  EglContext context;
  UiContext ui(nullptr, 15.0f);
  Framebuffer fb(width, height);
  SteppedLink link(s, 1.0 / 60.0);
  AppConfig config;
  config.scenario = s;
  config.scenario_label = "orbit";
  config.deterministic = true;
  GuiApp app(link, config);

  // Fill the plots with 60 s of 1 kHz samples ending now (the orbit's zero dynamics leave the
  // regular set after ~20 s, so the filler restarts its own simulation whenever that happens).
  ui.new_frame(width, height, 1.0 / 60, true);
  app.frame(fb);
  {
    const double t_now = app.report().latest->t;
    Simulation filler(s);
    app.history().clear();
    for (int k = 0; k < 60000; ++k) {
      if (!filler.step()) filler.reset(s);
      Sample x = filler.sample();
      x.t = t_now - 60.0 + 1e-3 * k;
      app.history().push(x);
    }
  }
  std::printf("history: %zu samples spanning %.1f s\n", app.history().size(),
              app.history().time(app.history().size() - 1) - app.history().time(0));

  for (const float window : {10.0f, 60.0f}) {
  app.set_plot_window(window);
  std::vector<double> ms, cpu_ms;
  for (int n = 0; n < frames + 10; ++n) {
    const auto t0 = Clock::now();
    ui.new_frame(width, height, 1.0 / 60, true);
    app.frame(fb);
    const auto t1 = Clock::now();
    glFinish();
    const double dt = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (n >= 10) {
      ms.push_back(dt);
      cpu_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }  // skip warm-up (shader JIT, font atlas upload)
  }
  const double med = percentile(ms, 0.5), p99 = percentile(ms, 0.99);
  std::printf("frame %dx%d, 60 s history, %2.0f s plot window, %d frames: median %.2f ms, p99 %.2f ms (%.0f fps at the median)\n",
              width, height, double(window), frames, med, p99, 1000.0 / med);
  std::printf("  of which: UI layout + GL command submission median %.2f ms\n", percentile(cpu_ms, 0.5));
  }
  app.set_plot_window(10.0f);

  // The same frame's parts: the 3D scene alone, and a bare clear of the framebuffer.
  {
    SceneRenderer scene_renderer;
    SceneInput scene;
    scene.vehicle = app.report().latest->x;
    std::vector<double> scene_ms, clear_ms;
    for (int n = 0; n < frames; ++n) {
      auto t0 = Clock::now();
      fb.bind();
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      glFinish();
      clear_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      t0 = Clock::now();
      scene_renderer.draw(scene, app.camera(), app.report().viewport, fb.height());
      glFinish();
      scene_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    std::printf("  of which: 3D scene median %.2f ms (%zu vertices); full-frame clear median %.2f ms\n",
                percentile(scene_ms, 0.5), scene_renderer.vertex_count(), percentile(clear_ms, 0.5));
  }

#ifdef SIGHTLINE_GUI_BINARY
  // The whole screenshot run, as a user or CI would start it.
  std::vector<double> wall;
  if (runs < 1) return 0;
  for (int r = 0; r < runs; ++r) {
    const std::string cmd = std::string(SIGHTLINE_GUI_BINARY) +
                            " --headless --size 1280x720 --frames 60 --screenshot /tmp/sightline_bench.png > /dev/null";
    const auto t0 = Clock::now();
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "screenshot run failed: %s\n", cmd.c_str());
      return 1;
    }
    wall.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::printf("headless screenshot run (1280x720, 60 frames, PNG): median %.2f s, max %.2f s over %d runs\n",
              percentile(wall, 0.5), percentile(wall, 1.0), runs);
#endif
  return 0;
}
