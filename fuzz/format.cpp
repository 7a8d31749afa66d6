// Fuzz target `format`: .weave text through the formatter; what parses must format, once, to the same tree.
#include <cstdint>
#include <cstdlib>
#include <memory>

#include "fuzz_support.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/lang/format.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using weave::diag::SourceFile;
  // format_recipe throws InternalError (uncaught: a crash) when its layout changes the syntax tree
  // or loses a comment; a second pass must change nothing.
  try {
    const std::string once = weave::lang::format_recipe(std::make_shared<const SourceFile>("fuzz.weave", weave::fuzz::text_of(data, size)));
    if (weave::lang::format_recipe(std::make_shared<const SourceFile>("fuzz.weave", once)) != once) std::abort();
  } catch (const weave::diag::UserError&) {
  }
  return 0;
}
