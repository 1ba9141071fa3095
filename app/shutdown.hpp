// SIGINT/SIGTERM -> a flag, so that tools shut down through their destructors (deleting the
// DDS participant removes its /dev/shm/fastrtps_* segments; dying on the signal would not).
#pragma once

#include <chrono>

namespace sightline::app {

// Installs handlers for SIGINT and SIGTERM that only set a flag. Idempotent.
void install_shutdown_signals();
bool shutdown_requested();
// Sleeps for `d`, or less if a shutdown signal arrives.
void sleep_unless_shutdown(std::chrono::milliseconds d);

}  // namespace sightline::app
