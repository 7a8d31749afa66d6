// Golden tests: the shipped acceptance maps must give their strict W-code byte for byte.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "data_path.hpp"
#include "weave/wcode/knit_rules.hpp"
#include "weave/wcode/knit_text.hpp"
#include "weave/wcode/make_program.hpp"
#include "weave/wcode/wcode_writer.hpp"

using namespace weave::wcode;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("golden: acceptance maps give the strict W-code beside them", "[golden]") {
  auto name = GENERATE(as<std::string>{}, "sample1", "sample2", "sample3");
  INFO(name);
  KnitFile k = load_knit(weave::test::data_path("acceptance/knit/" + name + ".knit"));
  require_valid(k);
  Program p = make_program(build_weaving_map(k.map), JobInfo{});
  CHECK(write_strict(p) == slurp(weave::test::data_path("acceptance/knit/" + name + ".wcode")));
}
