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

}  // namespace pdmls
