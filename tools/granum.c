/* granum.c -- the front command: `granum CMD [args]` dispatches to the
 * subcommand's entry point (one file per subcommand, tools/granum-CMD.c). */
#include <config.h>

#include <signal.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include <granum/gn_common.h>
#include "cli.h"

#define GN_COMMAND(name, fn, summary) int fn(int argc, char **argv);
#include "commands.def"
#undef GN_COMMAND

typedef struct {
  const char *name;
  int (*fn)(int, char **);
  const char *summary;
} command;

static const command commands[] = {
#define GN_COMMAND(name, fn, summary) { #name, fn, summary },
#include "commands.def"
#undef GN_COMMAND
  { NULL, NULL, NULL }
};

static int
usage(FILE *fp)
{
  fprintf(fp,
          "Usage: granum COMMAND [OPTIONS] [FILE...]\n"
          "granum %s: granular micro-macro mechanics from DEM contact dumps.\n"
          "\n"
          "Commands:\n",
          gn_version());
  for (const command *c = commands; c->name; c++)
    fprintf(fp, "  %-10s %s\n", c->name, c->summary);
  fprintf(fp,
          "\n"
          "`granum COMMAND --help` prints the options of a command;\n"
          "`man granum-COMMAND` documents every option and output column.\n"
          "Tables are TAB-separated with '#' provenance lines and one line\n"
          "of column names (man granum, TABLES).\n");
  return 0;
}

/* SIGINT, SIGTERM, SIGHUP: the temporary files of the outputs being
 * written are removed, then the signal ends the process as it would have
 * (so the shell sees it).  A signal ignored at the start (nohup) stays
 * ignored.  SIGKILL cannot be caught: then a FILE.tmpPID.* stays beside
 * the output (granum(1), FILES). */
static void
on_signal(int sig)
{
  gn_tempfiles_unlink();
  signal(sig, SIG_DFL);
  raise(sig);
}

static void
catch_signals(void)
{
  static const int sigs[] = { SIGINT, SIGTERM, SIGHUP };
  for (size_t k = 0; k < sizeof sigs / sizeof *sigs; k++) {
    struct sigaction old, sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    if (sigaction(sigs[k], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
      sigaction(sigs[k], &sa, NULL);
  }
}

int
main(int argc, char **argv)
{
  /* The library checks every GSL status itself; GSL must not abort. */
  gsl_set_error_handler_off();
  catch_signals();
  if (argc < 2) {
    usage(stdout);
    return 0;
  }
  const char *cmd = argv[1];
  if (strcmp(cmd, "-h") == 0 || strcmp(cmd, "--help") == 0
      || strcmp(cmd, "help") == 0)
    return usage(stdout);
  if (strcmp(cmd, "-V") == 0 || strcmp(cmd, "--version") == 0) {
    printf("granum %s\n", gn_version());
    return 0;
  }
  for (const command *c = commands; c->name; c++)
    if (strcmp(cmd, c->name) == 0)
      return c->fn(argc - 1, argv + 1);
  fputs("granum: '", stderr);
  cli_fputs_quoted(cmd, stderr);
  fputs("' is not a granum command.\n", stderr);
  fprintf(stderr, "Try 'granum --help'.\n");
  return 2;
}
