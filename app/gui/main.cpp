// sightline: the GUI (DESIGN.md Sec. 3, "Other executables"). Windowed through GLFW, or
// headless through EGL surfaceless (--headless, or automatically without DISPLAY); both render
// into the same offscreen framebuffer, so a screenshot is the same in either mode.
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <thread>
#include <variant>

#include "app/gui/app.hpp"
#include "app/gui/gl_context.hpp"
#include "app/gui/local_link.hpp"
#include "app/sim_options.hpp"
#ifdef SIGHTLINE_GUI_HAVE_DDS
#include "app/gui/remote_link.hpp"
#include "dds/ros2_bridge.hpp"
#endif

namespace {

using namespace sightline;
using namespace sightline::gui;

struct GuiOptions {
  bool headless = false;
  std::optional<int> frames;
  std::optional<std::string> screenshot;
  std::string size = "1280x720";
  double sim_time_per_frame = 1.0 / 60.0;
  double fps = 0;  // 0: no cap (headless renders flat out; a window waits for vsync)
  bool connect = false;
  std::string sweep;
};

float font_for(int height) { return height <= 400 ? 13.0f : height <= 800 ? 15.0f : 17.0f; }

// Renders frames until done; writes the screenshot of the last one. Returns the exit code.
template <class Window>
int run_frames(Window* window, GuiApp& app, UiContext& ui, Framebuffer& fb, const GuiOptions& o,
               bool deterministic, const std::optional<std::string>& screenshot) {
  const int frames = o.frames.value_or(-1);
  // ImGui sizes auto-fitting windows a frame or two late: never capture before frame 3.
  const int total = frames < 0 ? -1 : std::max(frames, screenshot ? 3 : 1);
  using Clock = std::chrono::steady_clock;
  const auto period = o.fps > 0 ? std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.fps))
                                : Clock::duration::zero();
  auto next_frame = Clock::now();
  for (int n = 0; total < 0 || n < total; ++n) {
    if (o.fps > 0) {  // a fixed rate, not a fixed sleep: the frame's own time is inside it
      std::this_thread::sleep_until(next_frame);
      next_frame = std::max(next_frame + period, Clock::now() - period);
    }
    if constexpr (!std::is_same_v<Window, std::nullptr_t>) {
      if (window->should_close()) break;
      glfwPollEvents();
      int w = 0, h = 0;
      window->framebuffer_size(w, h);
      if (w > 0 && h > 0) fb.resize(w, h);
    }
    ui.new_frame(fb.width(), fb.height(), deterministic ? o.sim_time_per_frame : 0.0, o.frames.has_value());
    app.frame(fb, n < frames || frames < 0);
    if constexpr (!std::is_same_v<Window, std::nullptr_t>) {
      fb.blit_to_default(fb.width(), fb.height());
      window->swap();
    }
  }
  if (screenshot) {
    const Image img = fb.read();
    if (!write_png(*screenshot, img)) {
      std::cerr << "sightline: cannot write screenshot " << *screenshot << "\n";
      return app::kExitIoError;
    }
    const std::optional<Sample>& shown = app.report().latest;
    std::cout << "sightline: wrote screenshot " << std::filesystem::absolute(*screenshot).string() << " ("
              << img.width << "x" << img.height << "), "
              << (shown ? fmt::format("sim time {:.3f} s", shown->t) : std::string("no sample received yet")) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"sightline: quadrotor pointing-altitude simulator, GUI (windowed or headless)"};
  app::ScenarioOptions so;
  so.default_law = kGuiDefaultLaw;
  cli.footer(app::exit_status_help(app::kGuiExitCodes));
  app::add_scenario_options(cli, so);
  // The GUI flies until closed: here --duration is where the run pauses (SessionOptions::pause_at).
  cli.get_option("--duration")->description("pause the run when sim time reaches S [s], once per run (default: never)");
  GuiOptions o;
  cli.add_flag("--headless", o.headless, "render through EGL surfaceless into an image, no window (default without DISPLAY)");
  cli.add_option("--frames", o.frames, "quit after N frames (headless default: 60)")->check(CLI::PositiveNumber);
  cli.add_option("--screenshot", o.screenshot, "write the last frame to PATH.png (headless default: sightline.png)");
  cli.add_option("--size", o.size, "frame size WxH in pixels")->capture_default_str();
  cli.add_option("--sim-time-per-frame", o.sim_time_per_frame,
                 "headless: simulated seconds per frame (deterministic stepping)")
      ->capture_default_str();
  cli.add_option("--fps", o.fps, "at most HZ frames a second (default: headless, as fast as it renders; a window, its vsync)")
      ->check(CLI::Range(0.1, 1000.0));
  cli.add_flag("--connect", o.connect, "show a sim running in another process over DDS");
  cli.add_option("--sweep", o.sweep,
                 "a sightline-sweep runs.csv (with its spec.yaml beside it) to show as a map: a click on a cell flies "
                 "that run");
  net::DdsOptions dds;
  app::add_dds_flags(cli, dds, "vehicle id to follow and command with --connect (with --ros2: of the GUI's own sim)");
  bool ros2 = false;
  net::Ros2Options ros2_opts;
  app::add_ros2_flags(cli, ros2, ros2_opts);
  if (auto code = app::parse_or_exit(cli, argc, argv)) return *code;
  if (const std::string p = app::ros2_flags_problem(ros2, dds); !p.empty()) {
    std::cerr << "sightline: " << p << "\n";
    return app::kExitBadInput;
  }
#ifdef SIGHTLINE_GUI_HAVE_DDS
  if (o.connect || ros2)
    if (const std::string p = net::prepare_security(dds); !p.empty()) {
      std::cerr << "sightline: " << p << "\n";
      return app::kExitBadInput;
    }
#endif
  if (ros2 && o.connect) {
    std::cerr << "sightline: --ros2 publishes the GUI's own sim; with --connect, start sightline-sim with --ros2\n";
    return app::kExitBadInput;
  }

  int width = 0, height = 0;
  {
    std::smatch m;
    if (!std::regex_match(o.size, m, std::regex(R"((\d{1,5})x(\d{1,5}))")) ||
        (width = std::stoi(m[1])) < 64 || (height = std::stoi(m[2])) < 64 || width > 8192 || height > 8192) {
      std::cerr << "sightline: --size: expected WxH with 64 <= W, H <= 8192, got '" << o.size << "'\n";
      return app::kExitBadInput;
    }
  }
  if (!(std::isfinite(o.sim_time_per_frame) && o.sim_time_per_frame > 0 && o.sim_time_per_frame <= 10)) {
    std::cerr << "sightline: --sim-time-per-frame: must be in (0, 10] s, got " << o.sim_time_per_frame << "\n";
    return app::kExitBadInput;
  }
  Scenario scenario;
  try {
    scenario = app::resolve_scenario(so);
  } catch (const ConfigError& e) {
    std::cerr << "sightline: " << e.what() << "\n";
    return app::kExitBadInput;
  }
#ifndef SIGHTLINE_GUI_HAVE_DDS
  if (o.connect || ros2) {
    std::cerr << "sightline: --connect and --ros2 need a build with SIGHTLINE_WITH_DDS=ON\n";
    return app::kExitBadInput;
  }
#endif

  const char* display = std::getenv("DISPLAY");
  if (!o.headless && (!display || !*display)) {
    std::cerr << "sightline: no DISPLAY; rendering headless (EGL surfaceless)\n";
    o.headless = true;
  }
  std::optional<std::string> screenshot = o.screenshot;
  if (o.headless) {
    if (!o.frames) o.frames = 60;
    if (!screenshot) screenshot = "sightline.png";
  }

  AppConfig config;
  config.scenario = scenario;
  config.scenario_label = scenario.name;  // "collision" for scenarios/collision.yaml: no checkout path in any image
  config.deterministic = o.headless;
  config.know_scenario = !o.connect;
  config.sweep_csv = o.sweep;

  try {
    std::unique_ptr<VehicleLink> link;
#ifdef SIGHTLINE_GUI_HAVE_DDS
    if (o.connect) {
      link = std::make_unique<RemoteLink>(dds);
    }
#endif
    const SampleRing* local_samples = nullptr;  // the ring of the GUI's own sim
    if (!link) {
      if (o.headless) {
        auto stepped = std::make_unique<SteppedLink>(scenario, o.sim_time_per_frame, so.duration);
        local_samples = &stepped->session().samples();
        link = std::move(stepped);
      } else {
        auto runner = std::make_unique<RunnerLink>(scenario, 1.0, false, so.duration);
        local_samples = &runner->runner().samples();
        link = std::move(runner);
      }
    }
#ifdef SIGHTLINE_GUI_HAVE_DDS
    std::unique_ptr<net::Ros2Bridge> ros2_bridge;  // declared after the link: stops before it
    if (ros2 && local_samples) {
      if (const auto* orbit = std::get_if<OrbitPlacement>(&scenario.initial)) ros2_opts.arc_radius = orbit->radius;
      ros2_bridge = std::make_unique<net::Ros2Bridge>(*local_samples, dds, ros2_opts);
    }
#endif
    int code = 0;
    if (o.headless) {
      EglContext context;
      UiContext ui(nullptr, font_for(height));
      Framebuffer fb(width, height);
      GuiApp app(*link, config);
      code = run_frames<std::nullptr_t>(nullptr, app, ui, fb, o, true, screenshot);
    } else {
      GlfwWindow window(width, height, "Sightline");
      UiContext ui(window.handle(), font_for(height));
      Framebuffer fb(width, height);
      GuiApp app(*link, config);
      code = run_frames(&window, app, ui, fb, o, false, screenshot);
    }
#ifdef SIGHTLINE_GUI_HAVE_DDS
    if (ros2_bridge) {
      ros2_bridge->finish();
      const net::Ros2Stats st = ros2_bridge->stats();
      std::cout << "sightline: ros2: " << st.published << " steps on /" << net::ros2_relative(ros2_opts.ros_namespace)
                << "/" << dds.vehicle_id << "/odom, /tf, wrench, task and /clock, " << st.markers << " marker arrays\n";
    }
#endif
    return code;
  } catch (const std::exception& e) {
    std::cerr << "sightline: " << e.what() << "\n";
    return app::kExitIoError;
  }
}
