// sightline-sweep: one base scenario flown over a grid (or a random sample) of its keys, one
// summary row per run in runs.csv (docs/sweeps.md). Every run's scenario is built and validated
// before the first one flies; the runs go to --threads workers; the rows are written in run order
// when all are done, or, on SIGINT/SIGTERM, those finished.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "app/exit_codes.hpp"
#include "app/shutdown.hpp"
#include "app/sim_options.hpp"
#include "core/batch/fleet.hpp"
#include "core/batch/sweep.hpp"

namespace {

using namespace sightline;
namespace fs = std::filesystem;

// Writes `text` to `path` through a temporary file, so a crash or a full disk never leaves a
// half-written runs.csv where a whole one was.
bool write_file(const fs::path& path, const std::string& text, std::string& error) {
  const fs::path tmp = path.string() + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      error = fmt::format("cannot write '{}'", tmp.string());
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) error = fmt::format("cannot rename '{}' to '{}': {}", tmp.string(), path.string(), ec.message());
  return !ec;
}

struct Shard {
  std::uint64_t index = 0, count = 1;
};

std::optional<Shard> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t a = 0, b = 0;
    const unsigned long long i = std::stoull(s.substr(0, slash), &a), n = std::stoull(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1 || n < 1 || i >= n || s[0] == '-' || s[slash + 1] == '-')
      return std::nullopt;
    return Shard{i, n};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string eta(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// Calls work(i) for i in [0, items) on `threads` workers while this thread shows the progress bar
// and watches for SIGINT/SIGTERM (then `cancel` is set, the workers stop taking work, and it
// returns false). work() must only touch its own i, and adds the runs it finished to `done`; the
// bar counts n runs.
template <class Work>
bool parallel_for(std::size_t items, std::size_t n, unsigned threads, std::atomic<bool>& cancel, bool tty,
                  const char* what, const Work& work) {
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0}, done{0}, finished{0};
  // The last item wakes this thread at once: polling alone cost every sweep a fixed wait (0.4 s
  // for a one-run sweep, with 0 s of CPU).
  std::mutex wake_mutex;
  std::condition_variable wake;
  {
    std::vector<std::jthread> workers;
    for (unsigned w = 0; w < std::min<std::size_t>(threads, std::max<std::size_t>(items, 1)); ++w)
      workers.emplace_back([&] {
        for (std::size_t i; !cancel.load(std::memory_order_relaxed) && (i = next.fetch_add(1)) < items;) {
          work(i, done);
          if (finished.fetch_add(1, std::memory_order_release) + 1 == items) {
            std::lock_guard lock(wake_mutex);  // no lost wake-up between the check and the wait
            wake.notify_all();
          }
        }
      });
    const auto bar = [&](std::size_t k) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = double(k) / std::max(elapsed, 1e-9);
      const int width = 30, filled = n == 0 ? width : int(width * double(k) / double(n));
      std::cerr << fmt::format("\r{} [{:#<{}}{:<{}}] {}/{} runs  {:.1f} runs/s  ETA {}\033[K", what, "", filled, "",
                               width - filled, k, n, rate, eta(double(n - k) / rate))
                << std::flush;
    };
    auto next_bar = std::chrono::steady_clock::now();
    std::unique_lock lock(wake_mutex);
    while (finished.load(std::memory_order_acquire) < items) {
      if (app::shutdown_requested()) {
        cancel.store(true);
        break;
      }
      if (tty && std::chrono::steady_clock::now() >= next_bar) {
        bar(done.load(std::memory_order_acquire));
        next_bar += std::chrono::milliseconds(200);
      }
      // A signal cannot notify: 20 ms bounds how late SIGINT is seen.
      wake.wait_for(lock, std::chrono::milliseconds(20),
                    [&] { return finished.load(std::memory_order_acquire) >= items; });
    }
    lock.unlock();
    if (tty) bar(done.load(std::memory_order_acquire));
  }  // joins the workers
  if (tty) std::cerr << "\n";
  return !cancel.load();
}

int sweep(const std::string& spec_path, const fs::path& out_dir, unsigned threads, const Shard& shard, bool quiet) {
  SweepSpec spec;
  std::string spec_text;
  std::optional<SweepBuilder> builder;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    spec = load_sweep_spec(spec_path);
    builder.emplace(spec);
    std::ifstream in(spec_path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    spec_text = resolved_spec_yaml(text.str(), spec);
  } catch (const ConfigError& e) {
    std::cerr << "sightline-sweep: " << e.what() << "\n";
    return app::kExitBadInput;
  }
  const std::uint64_t total = sweep_run_count(spec);
  // This shard's runs, by their values only: a run's scenario is built when it is checked and
  // again when it flies, so memory does not grow with the scenarios (a few hundred bytes a run).
  std::vector<std::uint64_t> index;
  for (std::uint64_t i = shard.index; i < total; i += shard.count) index.push_back(i);
  std::vector<std::vector<std::string>> values(index.size());
  for (std::size_t k = 0; k < index.size(); ++k) values[k] = sweep_run_values(spec, index[k]);
  const bool tty = !quiet && isatty(STDERR_FILENO);
  std::atomic<bool> cancel{app::shutdown_requested()};

  // Every run checked before the first flies; the lowest bad run is the one reported.
  std::mutex error_mutex;
  std::size_t first_bad = index.size();
  std::string bad_run;
  parallel_for(index.size(), index.size(), threads, cancel, tty, "checking", [&](std::size_t k, auto& done) {
    done.fetch_add(1, std::memory_order_relaxed);
    {
      std::lock_guard lock(error_mutex);
      if (k > first_bad) return;
    }
    try {
      builder->scenario(index[k], values[k]);
    } catch (const ConfigError& e) {
      std::lock_guard lock(error_mutex);
      if (k < first_bad) first_bad = k, bad_run = e.what();
    }
  });
  if (!bad_run.empty()) {
    std::cerr << "sightline-sweep: " << bad_run << "\n";
    return app::kExitBadInput;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << fmt::format("sightline-sweep: --out: cannot create '{}': {}\n", out_dir.string(), ec.message());
    return app::kExitBadInput;
  }
  const fs::path out = out_dir / (shard.count == 1 ? std::string("runs.csv")
                                                   : fmt::format("runs.shard-{}-of-{}.csv", shard.index, shard.count));
  const double duration = index.empty() ? spec.duration : builder->scenario(index[0], values[0]).sim.duration;
  if (!quiet)
    std::cerr << fmt::format("sightline-sweep: {} runs{} of {} s ({}), {} thread{}\n", index.size(),
                             shard.count == 1 ? "" : fmt::format(" (shard {}/{} of {})", shard.index, shard.count, total),
                             duration, spec.base, threads, threads == 1 ? "" : "s");

  // The fleet (core/batch/fleet.hpp) flies chunks of runs on every thread, tiles of the closed-form
  // laws vectorised; a chunk's scenarios are built when it flies, so memory holds one chunk.
  std::vector<std::optional<RunSummary>> results(index.size());
  constexpr std::size_t kChunk = 64 * kFleetTile;
  const std::size_t chunks = (index.size() + kChunk - 1) / kChunk;
  parallel_for(chunks, index.size(), 1, cancel, tty, "flying", [&](std::size_t c, auto& done) {
    const std::size_t begin = c * kChunk, end = std::min(index.size(), begin + kChunk);
    std::vector<Scenario> runs(end - begin);
    {  // built on every thread: a scenario costs about a tenth of a 10 s run in a tile
      std::atomic<std::size_t> next{begin};
      std::vector<std::jthread> builders;
      for (unsigned w = 0; w < threads; ++w)
        builders.emplace_back([&] {
          for (std::size_t k; (k = next.fetch_add(1)) < end;) runs[k - begin] = builder->scenario(index[k], values[k]);
        });
    }
    FleetOptions options;
    options.threads = threads;
    options.settle_threshold = spec.threshold;
    options.cancel = &cancel;
    options.on_done = [&](std::span<const std::size_t> finished) {
      done.fetch_add(finished.size(), std::memory_order_relaxed);
    };
    const std::vector<FleetResult> flown = fly_fleet(runs, options);
    for (std::size_t k = begin; k < end; ++k)  // the one worker writes; read after the join
      if (!flown[k - begin].summary.cancelled) results[k] = flown[k - begin].summary;
  });

  const bool header_with_run = shard.count != 1;
  std::string text = std::string(header_with_run ? kShardColumns : "") + sweep_csv_header(spec) + "\n";
  std::size_t written = 0, regular = 0;
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (!results[i]) continue;
    if (header_with_run) text += fmt::format("{},{},", index[i], total);
    text += sweep_csv_row(values[i], *results[i]) + "\n";
    ++written;
    regular += results[i]->stayed_regular;
  }
  std::string error;
  if (!write_file(out, text, error) || !write_file(out_dir / "spec.yaml", spec_text, error)) {
    std::cerr << "sightline-sweep: " << error << "\n";
    return app::kExitIoError;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (cancel.load()) {
    std::cerr << fmt::format("sightline-sweep: stopped: {} of {} runs finished and written to {}\n", written,
                             index.size(), out.string());
    return app::kExitInterrupted;
  }
  if (!quiet)
    std::cerr << fmt::format("sightline-sweep: {} runs in {:.2f} s ({} stayed regular) -> {}\n", written, wall, regular,
                             out.string());
  return app::kExitOk;
}

int merge(const std::vector<std::string>& files, const std::string& output) {
  std::string text;
  try {
    text = merge_sweep_shards(files);
  } catch (const ConfigError& e) {
    std::cerr << "sightline-sweep merge: " << e.what() << "\n";
    return app::kExitBadInput;
  }
  std::string error;
  if (!write_file(output, text, error)) {
    std::cerr << "sightline-sweep merge: " << error << "\n";
    return app::kExitIoError;
  }
  return app::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  app::install_shutdown_signals();  // first: a SIGINT while the spec is read still ends in exit 6
  CLI::App app{
      "sightline-sweep: fly one base scenario over a grid (or a random sample) of its keys and write\n"
      "one row of figures per run to DIR/runs.csv: where each law holds, recovers or leaves the regular\n"
      "set. The spec and the columns: docs/sweeps.md. Draw maps with scripts/sweep_maps.sh.",
      "sightline-sweep"};
  app.get_formatter()->column_width(30);
  app.footer(app::exit_status_help(app::kSweepExitCodes));
  std::string spec, shard_text;
  std::string out_dir = "sweep";
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  bool quiet = false;
  app.add_option("spec", spec, "the sweep spec (YAML: base, duration, runs, axes)");
  app.add_option("--out", out_dir, "folder for runs.csv (created if missing)")->capture_default_str();
  app.add_option("--threads", threads, "worker threads (default: all cores)")->check(CLI::Range(1u, 1024u));
  app.add_option("--shard", shard_text,
                 "I/N: fly only the runs whose index % N == I (0 <= I < N), into DIR/runs.shard-I-of-N.csv; join "
                 "the shards with 'merge'");
  app.add_flag("-q,--quiet", quiet, "no progress bar and no summary");
  CLI::App* merge_cmd = app.add_subcommand("merge", "join the shards' CSV files into the runs.csv one run writes");
  std::vector<std::string> files;
  std::string output;
  merge_cmd->add_option("files", files, "the shards' CSV files, in any order")->required();
  merge_cmd->add_option("-o,--output", output, "the merged runs.csv")->required();
  app.require_subcommand(0, 1);
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
  if (merge_cmd->parsed()) return merge(files, output);
  if (spec.empty()) {
    std::cerr << "sightline-sweep: give a sweep spec (sightline-sweep SPEC.yaml; --help)\n";
    return app::kExitBadInput;
  }
  Shard shard;
  if (!shard_text.empty()) {
    const auto s = parse_shard(shard_text);
    if (!s) {
      std::cerr << fmt::format("sightline-sweep: --shard: expected I/N with 0 <= I < N, got '{}'\n", shard_text);
      return app::kExitBadInput;
    }
    shard = *s;
  }
  return sweep(spec, out_dir, threads, shard, quiet);
}
