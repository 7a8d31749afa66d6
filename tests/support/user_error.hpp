// Test helper: the formatted diagnostics of the lang::UserError a call throws.
#pragma once

#include <string>

#include "weave/lang/diagnostics.hpp"

namespace weave::test {

/// Runs `fn`; returns the UserError's formatted diagnostics, or "" when it does not throw one.
template <class Fn>
std::string user_error(Fn&& fn) {
  try {
    fn();
  } catch (const weave::lang::UserError& e) {
    return e.diagnostics().str();
  }
  return "";
}

}  // namespace weave::test
