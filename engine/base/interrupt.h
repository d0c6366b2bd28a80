// Stopping long work at a safe point on SIGINT or SIGTERM. The engine's step and frame loops
// poll interruptSignal() and stop early once it is set; writers put nothing more in place
// (engine/base/file.h). Nothing sets it unless a host asks: the program calls
// installInterruptHandlers(), and a library host that does not gets the default behaviour of
// both signals (or calls requestInterrupt from its own handling). One flag for the process,
// since a signal handler can reach nothing else.
#pragma once

#include <atomic>
#include <csignal>
#include <string>

#include <signal.h>

namespace frond {

inline std::atomic<int> gInterruptSignal{0};  // the signal asked for, 0 for none
static_assert(std::atomic<int>::is_always_lock_free, "the handler stores to it");

// The signal (SIGINT, SIGTERM) that asked the work to stop, or 0.
inline int interruptSignal() { return gInterruptSignal.load(std::memory_order_relaxed); }

// Asks the polling loops to stop, as the handler does; 0 clears the request.
inline void requestInterrupt(int signal) { gInterruptSignal.store(signal, std::memory_order_relaxed); }

namespace detail {
inline void onInterruptSignal(int signal) {
    // A second signal is not waited on: the default action ends the process at once.
    if (gInterruptSignal.exchange(signal) != 0) {
        std::signal(signal, SIG_DFL);
        std::raise(signal);
    }
}
}  // namespace detail

// Makes SIGINT and SIGTERM set the flag instead of ending the process (a second one ends it).
inline void installInterruptHandlers() {
    struct sigaction action {};
    action.sa_handler = detail::onInterruptSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

// "SIGINT", "SIGTERM" or "signal N".
inline std::string interruptName(int signal) {
    if (signal == SIGINT) return "SIGINT";
    if (signal == SIGTERM) return "SIGTERM";
    return "signal " + std::to_string(signal);
}

// The shell's exit status for a process ended by `signal`: 130 for SIGINT, 143 for SIGTERM.
inline int interruptExitCode(int signal) { return 128 + signal; }

}  // namespace frond
