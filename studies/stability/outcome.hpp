#pragma once
// How a stability case ends (shared by the two halves of the stability study): a correct answer
// (error within the stated tolerance), a clearly named refusal (a pdmls::Error or a fit status), or
// a documented loss of accuracy (a finite answer whose error, given, exceeds the tolerance).

#include <cmath>
#include <optional>
#include <string>

#include "pdmls/core/error.hpp"
#include "pdmls/io/csv_writer.hpp"

namespace stability {

struct Outcome {
  std::string outcome;          // correct | refused | accuracy_loss
  std::optional<double> error;  // [m or -], empty when refused
  std::string message = "-";    // the refusal's text, or "-"
};

inline Outcome judged(double error, double tolerance) {
  if (!std::isfinite(error))  // never reported as a number: a non-finite answer is a refusal
    return {"refused", std::nullopt, "non-finite result"};
  return {error <= tolerance ? "correct" : "accuracy_loss", error};
}

inline Outcome refused(std::string message) {
  for (char& c : message)  // one CSV cell
    if (c == ',' || c == '"' || c == '\n') c = c == ',' ? ';' : ' ';
  return {"refused", std::nullopt, message};
}

// Runs `attempt` (returning an error size); a pdmls::Error is a named refusal.
template <class Attempt>
Outcome run_case(double tolerance, Attempt&& attempt) {
  try {
    return judged(attempt(), tolerance);
  } catch (const pdmls::Error& e) {
    return refused(e.what());
  }
}

/// The fitting extremes table (fitting_extremes.cpp).
pdmls::CsvTable fitting_extremes();

}  // namespace stability
