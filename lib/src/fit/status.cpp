#include "pdmls/fit/status.hpp"

namespace pdmls {

const char* to_string(FitStatus status) noexcept {
  switch (status) {
    case FitStatus::ok: return "ok";
    case FitStatus::too_few_neighbours: return "too_few_neighbours";
    case FitStatus::singular: return "singular";
    case FitStatus::ill_conditioned: return "ill_conditioned";
  }
  return "unknown";
}

int severity(FitStatus status) noexcept {
  switch (status) {
    case FitStatus::ok: return 0;
    case FitStatus::ill_conditioned: return 1;
    case FitStatus::singular: return 2;
    case FitStatus::too_few_neighbours: return 3;
  }
  return 4;
}

}  // namespace pdmls
