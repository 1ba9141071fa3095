// dds_test_sim: a stand-in for `sightline-sim --realtime --dds [--csv PATH]` built from the
// same pieces (Runner + SimBridge + CsvWriter on its own SampleRing cursor), so the DDS layer's
// end-to-end and interop tests do not depend on app/sightline_sim.cpp. The same scripts also
// run against the real sightline-sim (tests named *_sim).
//   dds_test_sim --domain N --vehicle-id ID --duration S [--csv PATH] [--allow-remote-commands]
//                [--wait-readers N [--wait-readers-timeout S]]
#include <iostream>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/sim_options.hpp"
#include "core/run/csv.hpp"
#include "core/run/runner.hpp"
#include "app/shutdown.hpp"
#include "dds/sim_bridge.hpp"

int main(int argc, char** argv) {
  using namespace sightline;
  CLI::App app{"dds_test_sim"};
  net::DdsOptions dds;
  double duration = 1.0, speed = 1.0;
  std::optional<std::string> csv;
  bool realtime = true, with_dds = true;  // accepted for command-line compatibility with sightline-sim
  app.add_flag("--realtime", realtime);
  app.add_flag("--dds", with_dds);
  app::add_dds_flags(app, dds, "vehicle id");
  app.add_flag("--allow-remote-commands", dds.allow_remote_commands);
  app.add_option("--publish-every", dds.publish_every);
  app.add_option("--duration", duration);
  app.add_option("--speed", speed);
  app.add_option("--csv", csv);
  double wait_timeout = 10;
  app.add_option("--wait-readers", dds.hold_for_readers);
  app.add_option("--wait-readers-timeout", wait_timeout);
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
  if (const std::string p = net::prepare_security(dds); !p.empty()) {
    std::cerr << "dds_test_sim: " << p << "\n";
    return app::kExitBadInput;
  }
  app::install_shutdown_signals();

  Scenario s = load_scenario("orbit");
  s.sim.duration = duration;
  RunnerOptions ro;
  ro.realtime = true;
  ro.speed = speed;
  ro.stop_at_duration = true;
  Runner runner(s, ro);
  std::optional<CsvWriter> writer;
  if (csv) writer.emplace(*csv);
  SampleRing::Cursor cursor = runner.samples().cursor(false);
  std::vector<Sample> batch;
  const auto drain = [&] {
    batch.clear();
    runner.samples().read(cursor, batch);
    if (writer)
      for (const Sample& x : batch)
        if (x.logged() && row_is_finite(x)) writer->write(x);
  };
  {
    net::SimBridge bridge(runner, dds);
    // As sightline-sim: the run starts once the readers asked for have matched.
    if (dds.hold_for_readers > 0 &&
        !bridge.wait_for_readers(dds.hold_for_readers, std::chrono::milliseconds(int(1000 * wait_timeout)))) {
      std::cerr << "dds_test_sim: --wait-readers: fewer than " << dds.hold_for_readers << " readers\n";
      return 1;
    }
    runner.start();
    while (!runner.finished() && !app::shutdown_requested()) {
      drain();
      app::sleep_unless_shutdown(std::chrono::milliseconds(5));
    }
    runner.stop();
    drain();
    bridge.finish();
    const net::BridgeStats st = bridge.stats();
    std::cerr << "dds_test_sim: published " << st.published << ", lost " << st.lost << ", commands accepted "
              << st.commands_accepted << ", refused " << st.commands_refused << "\n";
  }
  return 0;
}
