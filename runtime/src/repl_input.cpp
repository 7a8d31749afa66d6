// The REPL's input: libedit on a terminal (editing, history, Tab completion), plain lines otherwise.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <histedit.h>

#include <fmt/core.h>

#include "weave/runtime/console.hpp"
#include "weave/runtime/repl.hpp"

namespace weave::runtime {

namespace {

const char* prompt(EditLine*) { return "weave> "; }

/// Tab: complete the command word, or the argument of a command that has fixed words.
unsigned char complete(EditLine* el, int) {
  const LineInfo* li = el_line(el);
  const std::string before(li->buffer, static_cast<std::size_t>(li->cursor - li->buffer));
  const auto space = before.find_last_of(' ');
  const std::string word = space == std::string::npos ? before : before.substr(space + 1);
  std::vector<std::string_view> candidates;
  if (space == std::string::npos) {
    candidates = Repl::commands();
  } else {
    const auto first_end = before.find(' ');
    candidates = Repl::arguments(std::string_view(before).substr(0, first_end));
  }
  std::vector<std::string_view> matches;
  for (auto c : candidates)
    if (c.substr(0, word.size()) == word) matches.push_back(c);
  if (matches.empty()) return CC_ERROR;
  if (matches.size() == 1) {
    const std::string rest = std::string(matches[0].substr(word.size())) + " ";
    el_insertstr(el, rest.c_str());
    return CC_REFRESH;
  }
  std::string list = "\n";
  for (auto m : matches) list += std::string(m) + "  ";
  list += "\n";
  std::fputs(list.c_str(), stdout);
  return CC_REDISPLAY;
}

std::string history_path() {
  const char* home = std::getenv("HOME");
  return home && *home ? std::string(home) + "/.weave_history" : std::string();
}

int run_terminal(Repl& repl, std::atomic<int>& interrupts) {
  EditLine* el = el_init("weave", stdin, stdout, stderr);
  History* hist = history_init();
  HistEvent ev;
  history(hist, &ev, H_SETSIZE, 1000);
  history(hist, &ev, H_SETUNIQUE, 1);
  const std::string hpath = history_path();
  if (!hpath.empty()) history(hist, &ev, H_LOAD, hpath.c_str());
  el_set(el, EL_EDITOR, "emacs");
  el_set(el, EL_PROMPT, prompt);
  el_set(el, EL_HIST, history, hist);
  el_set(el, EL_ADDFN, "weave-complete", "complete a weave command", complete);
  el_set(el, EL_BIND, "^I", "weave-complete", nullptr);
  fmt::print("weave repl: `help` lists the commands, Tab completes, Ctrl-D or `quit` leaves\n");
  for (;;) {
    int count = 0;
    errno = 0;
    const char* line = el_gets(el, &count);
    if (!line || count <= 0) {
      if (errno == EINTR || interrupts.load() > 0) {  // Ctrl-C at the prompt: nothing to pause
        interrupts.store(0);
        fmt::print("\n(Ctrl-C pauses a running job; `quit` leaves)\n");
        continue;
      }
      fmt::print("\n");
      break;
    }
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    if (text.find_first_not_of(" \t") != std::string::npos) history(hist, &ev, H_ENTER, text.c_str());
    interrupts.store(0);
    if (!repl.execute(text)) break;
  }
  if (!hpath.empty()) history(hist, &ev, H_SAVE, hpath.c_str());
  history_end(hist);
  el_end(el);
  return 0;
}

}  // namespace

int run_repl(Repl& repl, bool terminal) {
  std::atomic<int>& interrupts = install_interrupt_handler();
  repl.set_interrupts(&interrupts);
  if (terminal) {
    repl.poll_terminal_while_running(true);
    return run_terminal(repl, interrupts);
  }
  char* buf = nullptr;
  std::size_t cap = 0;
  for (;;) {
    errno = 0;
    const ssize_t n = ::getline(&buf, &cap, stdin);
    if (n < 0) {
      if (errno == EINTR) {
        clearerr(stdin);
        continue;
      }
      break;
    }
    std::string text(buf, static_cast<std::size_t>(n));
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    interrupts.store(0);
    if (!repl.execute(text)) break;
  }
  std::free(buf);
  return repl.failures() > 0 ? 1 : 0;
}

}  // namespace weave::runtime
