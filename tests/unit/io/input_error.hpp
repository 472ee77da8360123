#pragma once
// Shared by the io readers' tests: the message of the input error a call throws.

#include <string>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"

namespace pdmls::test {

// The message of the input error `f()` throws; fails the test if it throws none or another kind.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error thrown";
  return {};
}

}  // namespace pdmls::test

#define EXPECT_HAS(message, part) EXPECT_NE((message).find(part), std::string::npos) << (message)
