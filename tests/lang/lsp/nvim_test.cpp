// A real LSP client: headless Neovim runs tests/data/lsp/nvim_session.lua against the built `weave lsp`.
#include <catch2/catch.hpp>

#include <filesystem>

#include "../../runtime/process.hpp"
#include "data_path.hpp"

TEST_CASE("lsp nvim: Neovim gets the diagnostic, applies the fix, and asks hover, completion, definition and formatting", "[lsp][nvim]") {
  REQUIRE_FALSE(std::string(WEAVE_NVIM).empty());  // scripts/bootstrap installs neovim
  const std::filesystem::path dir = std::filesystem::current_path() / "lsp-nvim";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string recipe = (dir / "mistake.weave").string();
  std::filesystem::copy_file(weave::test::data_path("lsp/mistake.weave"), recipe);
  const pid_t pid = weave::test::spawn(
      {WEAVE_NVIM, "--headless", "--clean", "-c", "luafile " + weave::test::data_path("lsp/nvim_session.lua")},
      (dir / "out.txt").string(), (dir / "err.txt").string(), "",
      {"WEAVE=" + weave::test::weave_exe(), "RECIPE=" + recipe, "HOME=" + dir.string(), "XDG_STATE_HOME=" + dir.string(),
       "XDG_DATA_HOME=" + dir.string(), "XDG_CACHE_HOME=" + dir.string()});
  const int rc = weave::test::wait_exit(pid);
  std::string err;
  weave::diag::read_file_if_exists((dir / "err.txt").string(), err);
  INFO(err);
  CHECK(rc == 0);
  CHECK(err.find("ALL PASSED") != std::string::npos);
  // The client only edited its buffer: the file on disk still has the mistake.
  std::string text;
  weave::diag::read_file_if_exists(recipe, text);
  CHECK(text.find("warp = coton") != std::string::npos);
}
