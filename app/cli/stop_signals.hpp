#pragma once
// Ctrl-C and SIGTERM for long CLI jobs: the signal only sets a pending stop,
// which the job's loop asks for, so every job stops cleanly between steps.
// Works whatever threads exist (see stop_signals.cpp for why that matters).
namespace seedumi::cli {

// Installs the handlers; idempotent. Call before a long job starts.
void install_stop_signals();
// Waits up to timeout_ms; true when SIGINT or SIGTERM arrived (each signal is reported once).
bool interrupted_within(int timeout_ms);

}  // namespace seedumi::cli
