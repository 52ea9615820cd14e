/* line: the REPL's input through readline on a terminal, through stdio otherwise (see line.h).
 *
 * readline runs in its callback mode, under our own pselect loop: that is what lets Ctrl-C at the prompt
 * clear the line (readline's own SIGINT handling would re-raise the signal and end the program). */
#include "repl/line.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <unistd.h>

#include <readline/readline.h>

#include "repl/completion.h"
#include "repl/histfile.h"

static int on_terminal;
static volatile sig_atomic_t got_sigint, got_sigwinch, got_sigtstp;
static char *typed;  /* the line readline handed over */
static int finished; /* readline has handed over a line, or NULL for Ctrl-D */

static void on_signal(int sig) {
  if (sig == SIGINT) got_sigint = 1;
  else if (sig == SIGTSTP) got_sigtstp = 1;
  else got_sigwinch = 1;
}

/* No SA_RESTART: the signal must interrupt pselect (or a plain read) so the loop sees it. */
static void set_handler(int sig, void (*handler)(int)) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, NULL);
}

/* Removing the handler here, not after, stops readline from printing the prompt again for a next line. */
static void on_line(char *line) {
  typed = line;
  finished = 1;
  rl_callback_handler_remove();
}

void line_open(lua_State *L) {
  on_terminal = isatty(STDIN_FILENO);
  if (!on_terminal) return;
  rl_readline_name = "bonelab"; /* for $if bonelab in ~/.inputrc */
  rl_catch_signals = 0;         /* our loop handles SIGINT and SIGWINCH */
  rl_catch_sigwinch = 0;
  completion_install(L);
  histfile_open(LINE_HISTORY_MAX);
  /* For the whole session, so that a Ctrl-C typed between two chunks does not end the program either. */
  set_handler(SIGINT, on_signal);
  set_handler(SIGWINCH, on_signal);
}

void line_close(void) {
  if (!on_terminal) return;
  histfile_close();
  set_handler(SIGINT, SIG_DFL);
  set_handler(SIGWINCH, SIG_DFL);
}

void line_remember(const char *chunk) {
  if (on_terminal) histfile_remember(chunk);
}

/* Ctrl-C at the prompt: show it, forget the line, and leave readline's callback mode cleanly. */
static void cancel_line(void) {
  rl_free_line_state();
  rl_callback_sigcleanup();
  rl_echo_signal_char(SIGINT);
  rl_crlf();
}

/* Ctrl-Z at the prompt: give the terminal back as it was before stopping, and take it again on fg. */
static void suspend(void) {
  sigset_t tstp;
  sigemptyset(&tstp);
  sigaddset(&tstp, SIGTSTP);
  got_sigtstp = 0;
  rl_cleanup_after_signal();
  set_handler(SIGTSTP, SIG_DFL);
  raise(SIGTSTP); /* pending while blocked: the unblock stops the program */
  sigprocmask(SIG_UNBLOCK, &tstp, NULL);
  sigprocmask(SIG_BLOCK, &tstp, NULL);
  set_handler(SIGTSTP, on_signal);
  rl_reset_after_signal();
  rl_forced_update_display();
}

/* What the signals that interrupted pselect ask for, other than Ctrl-C. */
static void handle_signals(void) {
  if (got_sigwinch) {
    got_sigwinch = 0;
    rl_resize_terminal();
  }
  if (got_sigtstp) suspend();
}

/* Feeds readline the characters of stdin until it has a line, Ctrl-D or Ctrl-C. The signals are blocked
 * except inside pselect, so that none slips in between the check of its flag and the wait. A Ctrl-C typed
 * while no chunk ran and no prompt was up is forgotten. */
static line_status read_terminal(const char *prompt, char **out) {
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGWINCH);
  sigaddset(&block, SIGTSTP);
  sigprocmask(SIG_BLOCK, &block, &old);
  set_handler(SIGTSTP, on_signal);
  got_sigint = got_sigtstp = finished = 0;
  typed = NULL;
  rl_callback_handler_install(prompt, on_line);
  while (!finished && !got_sigint) {
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(STDIN_FILENO, &fds);
    int r = pselect(STDIN_FILENO + 1, &fds, NULL, NULL, NULL, &old);
    int interrupted = r < 0 && errno == EINTR; /* before the handlers' calls change errno */
    handle_signals();
    if (r > 0) rl_callback_read_char();
    else if (r < 0 && !interrupted) break;
  }
  if (got_sigint && !finished) cancel_line();
  rl_callback_handler_remove();
  set_handler(SIGTSTP, SIG_DFL); /* a running chunk stops as any program does */
  sigprocmask(SIG_SETMASK, &old, NULL);
  if (!finished) return got_sigint ? LINE_CANCEL : LINE_EOF;
  *out = typed;
  return typed ? LINE_OK : LINE_EOF;
}

/* Not a terminal (bonelab -i < file): the prompt is still written, and the line read after it, as lua
 * (through readline) does, so that the output reads as the session would on a terminal. */
static line_status read_stream(const char *prompt, char **out) {
  fputs(prompt, stdout);
  fflush(stdout);
  char *line = NULL;
  size_t size = 0;
  ssize_t n = getline(&line, &size, stdin);
  if (n < 0) {
    free(line);
    return LINE_EOF;
  }
  if (n > 0 && line[n - 1] == '\n') line[n - 1] = '\0';
  puts(line);
  *out = line;
  return LINE_OK;
}

line_status line_read(const char *prompt, char **out) {
  fflush(stdout);
  return on_terminal ? read_terminal(prompt, out) : read_stream(prompt, out);
}
