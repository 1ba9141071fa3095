// The exit codes of each Sightline executable: one table per program, printed by its --help
// (exit_status_help) and listed in docs/cli.md, "Exit codes" (docs.exit_codes,
// scripts/doc_exit_codes.py, checks the two agree; the sessions in that section reach each code).
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace sightline::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitIoError = 1;    // a file, pipe or DDS participant failed at run time
inline constexpr int kExitBadInput = 2;   // bad arguments or scenario (the message names them)
inline constexpr int kExitIrregular = 3;  // the run left the regular set
inline constexpr int kExitRefused = 4;    // sightline-cmd: the sim refused the command
inline constexpr int kExitNoAck = 5;      // sightline-cmd: no ack / echo: --timeout passed
inline constexpr int kExitInterrupted = 6;  // sightline-sweep: stopped by SIGINT/SIGTERM

struct ExitCode {
  int code;
  std::string_view meaning;
};

inline constexpr ExitCode kSimExitCodes[] = {
    {kExitOk, "the run completed"},
    {kExitIoError, "the CSV could not be written (disk full, a closed pipe), a batch --dds sample did not reach the wire, or --wait-readers timed out"},
    {kExitBadInput, "bad arguments or scenario, or a --csv path that cannot be opened (the message names the flag or key and the value)"},
    {kExitIrregular, "the run left the regular set (the message says which monitor); the CSV up to there is complete"},
};
inline constexpr ExitCode kEchoExitCodes[] = {
    {kExitOk, "--count samples printed, or stopped by SIGINT/SIGTERM"},
    {kExitIoError, "the output could not be written (disk full, a closed pipe)"},
    {kExitBadInput, "bad arguments (also --csv with all vehicles, or a --csv path that cannot be opened)"},
    {kExitNoAck, "--timeout passed before --count samples arrived"},
};
inline constexpr ExitCode kCmdExitCodes[] = {
    {kExitOk, "the sim accepted and applied the command"},
    {kExitIoError, "DDS could not be set up (for example a --discovery-server host that does not resolve)"},
    {kExitBadInput, "bad arguments"},
    {kExitRefused, "the sim refused the command (the reason is printed)"},
    {kExitNoAck, "no acknowledgement (or, for omitted values, no state) within --timeout"},
};
inline constexpr ExitCode kGuiExitCodes[] = {
    {kExitOk, "the window was closed, or the headless frames were rendered and written"},
    {kExitIoError, "no OpenGL/EGL context, or the screenshot could not be written"},
    {kExitBadInput, "bad arguments or scenario"},
};
inline constexpr ExitCode kCompareExitCodes[] = {
    {kExitOk, "the table was printed (leaving the regular set is a result, not an error)"},
    {kExitIoError, "the table could not be written (a closed pipe, disk full)"},
    {kExitBadInput, "bad arguments or scenario"},
};

inline constexpr ExitCode kSweepExitCodes[] = {
    {kExitOk, "every run flew and runs.csv was written (a run leaving the regular set is a result, not an error); merge: the shards were joined"},
    {kExitIoError, "runs.csv (or merge's output) could not be written"},
    {kExitBadInput, "bad arguments or spec: an unknown axis, an empty range, a value some run cannot fly (the message names the axis and the value); merge: shards that do not fit together (a run missing or twice, other columns)"},
    {kExitInterrupted, "stopped by SIGINT/SIGTERM: the runs finished by then are written"},
};

// "Exit status:\n  0  meaning\n  1  meaning\n...": the --help footer.
inline std::string exit_status_help(std::span<const ExitCode> codes) {
  std::string s = "Exit status:";
  for (const ExitCode& c : codes) s += "\n  " + std::to_string(c.code) + "  " + std::string(c.meaning);
  return s;
}

}  // namespace sightline::app
