#pragma once
// One replaceable log sink for all library code (library code never prints).

#include <functional>
#include <string>

namespace ink {

enum class LogLevel { Debug, Info, Warning, Error };

/// Receives every message the library logs. Must be thread-safe if set.
using LogSink = std::function<void(LogLevel, const std::string&)>;

/// Installs a sink (an empty function restores the default, which discards).
void set_log_sink(LogSink sink);

/// Sends a message to the current sink.
void log(LogLevel level, const std::string& message);

/// Name of a level ("debug", "info", "warning", "error").
const char* to_string(LogLevel level);

}  // namespace ink
