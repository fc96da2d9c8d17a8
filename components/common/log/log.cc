#include "components/common/log/log.h"

#include <spdlog/sinks/stdout_sinks.h>

#include <cstdlib>
#include <memory>

namespace mqa {
namespace {

std::shared_ptr<spdlog::logger> MakeLogger() {
  auto logger =
      std::make_shared<spdlog::logger>("mqa", std::make_shared<spdlog::sinks::stderr_sink_mt>());
  logger->set_pattern(LogPattern("mqa"));
  const char* level = std::getenv("MQA_LOG_LEVEL");
  logger->set_level(level != nullptr && *level != '\0' ? spdlog::level::from_str(level)
                                                       : spdlog::level::info);
  // Warnings and errors reach the terminal (or the launcher's pipe) at once.
  logger->flush_on(spdlog::level::warn);
  return logger;
}

}  // namespace

std::string LogPattern(std::string_view component) {
  return "[%Y-%m-%d %H:%M:%S.%e] [" + std::string(component) + "] [%l] %v";
}

spdlog::logger& Log() {
  static const std::shared_ptr<spdlog::logger> logger = MakeLogger();
  return *logger;
}

void SetLogComponent(std::string_view component) { Log().set_pattern(LogPattern(component)); }

}  // namespace mqa
