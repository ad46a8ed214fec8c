/* cli.h -- what every granum subcommand shares: messages with the command's
 * name, strict number parsing, lists and ranges, the common output options
 * and the provenance header of a table.  No physics here. */
#ifndef GN_CLI_H
#define GN_CLI_H

#include <getopt.h>
#include <limits.h> /* LONG_MAX: cli_option_long without an upper limit */
#include <stddef.h>
#include <stdio.h>

#include <granum/gn_error.h>
#include <granum/gn_io.h>
#include <granum/gn_table.h>

/* Exit statuses (granum.1, EXIT STATUS). */
enum {
  CLI_EXIT_OK = 0,
  CLI_EXIT_INPUT = 1,  /* bad input or I/O */
  CLI_EXIT_USAGE = 2,  /* usage error */
  CLI_EXIT_NUMERIC = 3 /* numerical failure */
};

typedef struct {
  const char *cmd; /* subcommand name, e.g. "tensor" */
  int argc;
  char **argv; /* argv[0] is the subcommand name */
  int nerrors; /* usage errors collected by cli_usage() */
  /* the command line as typed, shell-quoted, taken by cli_init() before
   * getopt_long permutes argv (for the "# command:" provenance line) */
  char cmdline[4096];
} cli_ctx;

void cli_init(cli_ctx *c, const char *cmd, int argc, char **argv);

/* s to fp with every control byte (below 0x20, 0x7f, the C1 controls)
 * as \xNN, as gn_error_set does: input never reaches the terminal raw.
 * cli_error, cli_usage and cli_input_error print through it. */
void cli_fputs_quoted(const char *s, FILE *fp);
/* "granum CMD: message" on stderr. */
void cli_error(const cli_ctx *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Collect a usage error (printed now, counted); the caller checks
 * c->nerrors after parsing every option and calls cli_usage_exit(). */
void cli_usage(cli_ctx *c, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Print "Try 'granum CMD --help'." and return CLI_EXIT_USAGE. */
int cli_usage_exit(const cli_ctx *c);

/* The names of an enum's values for a message, "a, b or c": name_fn(0),
 * name_fn(1), ... up to the first NULL (the library's gn_M_T_name, HACKING
 * section 9), so that a message lists what the parser takes.  buf is an
 * array. */
void cli_join_names(char *buf, size_t len, const char *const *names, size_t n);
#define CLI_ENUM_LIST(buf, name_fn)                                            \
  do {                                                                         \
    const char *n_[32];                                                        \
    size_t k_ = 0;                                                             \
    while (k_ < 32 && (n_[k_] = (name_fn)((int)k_)) != NULL)                   \
      k_++;                                                                    \
    cli_join_names((buf), sizeof(buf), n_, k_);                                \
  } while (0)
/* One option of a --help text: opt (e.g. "      --binning B") in the
 * first 25 columns, then the printf-formatted text wrapped at 75 columns
 * under column 25. */
void cli_help_item(FILE *fp, const char *opt, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* An enum-valued option's help, its names from the library's registry
 * (CLI_ENUM_LIST): before + "a, b or c" + after. */
#define CLI_HELP_ENUM(fp, opt, before, name_fn, after)                         \
  do {                                                                         \
    char l_[512];                                                              \
    CLI_ENUM_LIST(l_, name_fn);                                                \
    cli_help_item((fp), (opt), "%s%s%s", (before), l_, (after));               \
  } while (0)
/* The usage error of an enum-valued option: "OPT: 'ARG' is not " + what +
 * "a, b or c" (CLI_ENUM_LIST; c a cli_ctx *). */
#define CLI_USAGE_ENUM(c, opt, arg, what, name_fn)                             \
  do {                                                                         \
    char l_[512];                                                              \
    CLI_ENUM_LIST(l_, name_fn);                                                \
    cli_usage((c), "%s: '%s' is not %s%s", (opt), (arg), (what), l_);          \
  } while (0)
/* "granum CMD: FILE:LINE: message" from an error context. */
void cli_input_error(const cli_ctx *c, const gn_errctx *e);
/* Map a library status to an exit status (input/IO -> 1, numeric -> 3). */
int cli_exit_status(int status);

/* Strict parsing: the whole string must be the number.  0 on success. */
int cli_parse_double(const char *s, double *v);
int cli_parse_long(const char *s, long *v);
/* A list "a,b,c", a range "lo:hi:step" (hi included when within 1e-9 of a
 * step) or a mixture "1,2:5:1,10".  *v is malloc'ed.  0 on success. */
int cli_parse_doubles(const char *s, double **v, size_t *n);
/* The same; on failure why (len bytes, may be NULL) says what is wrong:
 * "range 0.7:0.6:0.01: lo > hi with a positive step (descending:
 * 0.7:0.6:-0.01)", "'x' is not a number", ... */
int cli_parse_doubles_why(const char *s, double **v, size_t *n, char *why,
                          size_t len);
/* "a,b,c" split into malloc'ed strings (free with cli_free_names). */
int cli_parse_names(const char *s, char ***names, size_t *n);
void cli_free_names(char **names, size_t n);
/* --only NAMES of state, cg and polar: the index find() gives each name
 * (0 when it names a column, its index in *k) into cols, at most max of
 * them, *n their number; only NULL: the `all` columns 0, 1, ... (at most
 * max).  A list that is not one, or a name find() does not know (its
 * message ends with `hint`), is a usage error in c. */
void cli_only_columns(cli_ctx *c, const char *only,
                      int (*find)(const char *name, void *ctx, size_t *k),
                      void *ctx, size_t all, const char *hint, size_t *cols,
                      size_t max, size_t *n);
/* "x,y,z" -> a unit vector; 0 on success. */
int cli_parse_axis(const char *s, double axis[3]);

/* The output options every table-writing subcommand takes. */
typedef struct {
  const char *output; /* -o FILE; NULL = stdout */
  gn_table_format format;
  int precision; /* 17 */
  int header;    /* 1; --no-header sets 0 */
} cli_output;

/* Long options for cli_output, to splice into a getopt_long table:
 * {"output",'o'}, {"format",CLI_OPT_FORMAT}, {"precision",CLI_OPT_PRECISION},
 * {"no-header",CLI_OPT_NOHEADER}, {"help",'h'}, {"version",'V'}. */
enum {
  CLI_OPT_FORMAT = 1000,
  CLI_OPT_PRECISION,
  CLI_OPT_NOHEADER,
  CLI_OPT_INFORMAT,
  CLI_OPT_CONTACTS,
  CLI_OPT_MAP,
  CLI_OPT_PRESET,
  CLI_OPT_DEDUP,
  CLI_OPT_WALLS,
  CLI_OPT_WALLS_KEYS,
  CLI_OPT_FIRST_FREE = 1100 /* subcommands number their own from here */
};
#define CLI_OUTPUT_LONGOPTS                                                    \
  { "output", required_argument, NULL, 'o' },                                  \
      { "format", required_argument, NULL, CLI_OPT_FORMAT },                   \
      { "precision", required_argument, NULL, CLI_OPT_PRECISION },             \
      { "no-header", no_argument, NULL, CLI_OPT_NOHEADER },                    \
      { "help", no_argument, NULL, 'h' },                                      \
  {                                                                            \
    "version", no_argument, NULL, 'V'                                          \
  }
/* The usage lines of those options, for --help. */
#define CLI_OUTPUT_HELP                                                        \
  "  -o, --output FILE      write the table to FILE (default: stdout)\n"       \
  "      --format tsv|csv   field separator: TAB or comma [tsv]\n"             \
  "      --precision N      significant digits, 1..17 [17]\n"                  \
  "      --no-header        omit the # lines and the column-name line\n"       \
  "  -h, --help             print this help and exit\n"                        \
  "  -V, --version          print the version and exit\n"

void cli_output_init(cli_output *o);
/* Handle one of the common options; returns 1 when `opt` was one of them
 * (usage errors are collected in c), 0 otherwise.  -h and -V are not
 * handled here (the caller prints its own help). */
int cli_output_option(cli_ctx *c, cli_output *o, int opt, const char *arg);

/* Open the table writer with the provenance lines:
 *   # granum CMD VERSION
 *   # command: granum CMD ARGS...
 * On failure prints the message and returns NULL. */
gn_table_writer *cli_table_open(const cli_ctx *c, const cli_output *o);
/* Close (commit on success); prints on failure; returns the exit status
 * to use (status_so_far when it is already non-zero). */
int cli_table_close(const cli_ctx *c, gn_table_writer **w, int status_so_far);

/* The dump-input options of the subcommands that read DEM dumps
 * (state, convert, ...): they fill a gn_io_reader_opts. */
#define CLI_INPUT_LONGOPTS                                                     \
  { "in-format", required_argument, NULL, CLI_OPT_INFORMAT },                  \
      { "contacts", required_argument, NULL, CLI_OPT_CONTACTS },               \
      { "map", required_argument, NULL, CLI_OPT_MAP },                         \
      { "preset", required_argument, NULL, CLI_OPT_PRESET },                   \
  {                                                                            \
    "dedup", no_argument, NULL, CLI_OPT_DEDUP                                  \
  }
/* Their usage lines, for --help (the format names from gn_io's registry). */
void cli_input_help(FILE *fp);
/* "auto native lammps ..." (the registry's names) into buf; buf. */
const char *cli_format_names(char *buf, size_t len);
/* "native, LAMMPS, ..." (the registry's titles) into buf; buf. */
const char *cli_format_titles(char *buf, size_t len);
/* Handle -F/--in-format, --contacts, --map, --preset, --dedup; 1 when
 * handled. */
int cli_input_option(cli_ctx *c, gn_io_reader_opts *o, int opt,
                     const char *arg);

/* --walls FILE and --walls-keys KEYS (state and cg): LIGGGHTS's compute
 * wall/gran/local dumped beside the contacts (cli_loop.walls). */
#define CLI_WALLS_LONGOPTS                                                     \
  { "walls", required_argument, NULL, CLI_OPT_WALLS },                         \
  {                                                                            \
    "walls-keys", required_argument, NULL, CLI_OPT_WALLS_KEYS                  \
  }

/* Every --contacts argument given, in order (the option may be repeated
 * for a file series): their number, the list in *list (valid until exit).
 * cli_contacts_add appends one (0, or -1 out of memory). */
int cli_contacts(const char *const **list);
int cli_contacts_add(const char *arg);

/* Print "granum CMD VERSION" to stdout; returns 0. */
int cli_version(const cli_ctx *c);

/* ---- option values with a domain, unknown options, columns by name ------
 * (shared by the subcommands so that they word these errors alike) */
typedef enum {
  CLI_REAL,     /* any finite number */
  CLI_POSITIVE, /* finite, > 0 */
  CLI_NONNEG,   /* finite, >= 0 */
  CLI_WIDTH,    /* a width r_max/r_min: >= 1, +inf allowed */
  CLI_FRACTION, /* a volume fraction: 0 < x < 1 */
  CLI_UNIT,     /* a fraction or probability: 0 <= x <= 1 */
  CLI_EXPONENT, /* Eq. 12's alpha: 0 < x <= 1 */
  CLI_C1,       /* Eq. 12's C1: 0 <= x <= 100 */
  CLI_OPEN01,   /* a significance level, a tolerance: 0 < x < 1 */
  CLI_TOL01     /* a relative tolerance that may be 0: 0 <= x < 1 */
} cli_domain;
/* The rows of one snapshot (state, cg, particles, polar, ...), issue 9:
 * an infinite value is an overflow (each input value is within +-1e100,
 * but sums and products of them need not be), never a number in a row.
 * cli_rows_begin holds the rows that follow (gn_table_hold); cli_rows_end
 * writes them, or, when a cell held is +-inf (or inf_col is not NULL: a
 * column the caller found infinite outside the table cells), drops them
 * and returns GN_ERANGE with "step S: COLUMN overflows the range of a
 * double (inf); no row written" in e (the loop then exits 3 with the
 * "# incomplete" line).  GN_ENOMEM / GN_EIO (naming out) otherwise. */
int cli_rows_begin(gn_table_writer *w, gn_errctx *e);
int cli_rows_end(gn_table_writer *w, long step, const char *inf_col,
                 const char *out, gn_errctx *e);
/* Eq. 10's gamma_p for the jamming fraction nuc (either NaN: nothing to
 * check): 0 when |gamma_p| ln(1/nuc) < 1, the non-linear term of p* below
 * the linear one for every nu < 1; otherwise "granum CMD: WHAT: ..." on
 * stderr and -1 (the caller exits 2). */
int cli_check_gamma_p(const cli_ctx *c, double gamma_p, double nuc,
                      const char *what);
/* 1 when x is in domain d (NaN never is; +inf only for CLI_WIDTH); its
 * description for messages ("a number in [0, 100]"). */
int cli_in_domain(double x, cli_domain d);
const char *cli_domain_name(cli_domain d);
/* The argument of --OPT as one number of the domain; otherwise a usage
 * error naming the option and the value is collected.  0 on success. */
int cli_option_double(cli_ctx *c, const char *opt, const char *arg,
                      cli_domain d, double *v);
/* The argument of --OPT as a whole number in [lo, hi] into *v; otherwise
 * "--OPT: 'ARG' is not a whole number in [LO, HI]" (">= LO" when hi is
 * LONG_MAX) is collected and *v is left as it was.  0 on success. */
int cli_option_long(cli_ctx *c, const char *opt, const char *arg, long lo,
                    long hi, long *v);
/* The index of --OPT's argument among the NULL-terminated names (a
 * tool's own choices, e.g. --sample cell|point; case-insensitive, as the
 * library's gn_M_T_parse, HACKING section 9); otherwise "--OPT: 'ARG' is
 * not a, b or c" is collected and -1 returned. */
int cli_option_pick(cli_ctx *c, const char *opt, const char *arg,
                    const char *const *names);
/* The same into an int (hi <= INT_MAX). */
int cli_option_int(cli_ctx *c, const char *opt, const char *arg, long lo,
                   long hi, int *v);
/* The argument of --OPT as three finite numbers X,Y,Z into v (a vector:
 * --gravity); otherwise "--OPT: 'ARG' is not three numbers WHAT" is
 * collected and v is left as it was.  0 on success. */
int cli_option_vec3(cli_ctx *c, const char *opt, const char *arg,
                    const char *what, double v[3]);
/* The same for a list or range (cli_parse_doubles); the previous *v is
 * freed and replaced (NULL, 0 on error). */
int cli_option_doubles(cli_ctx *c, const char *opt, const char *arg,
                       cli_domain d, double **v, size_t *n);
/* getopt_long for every command: the next option, or -1 at the end.  An
 * unknown option or a missing argument is never returned.  A missing
 * argument is collected as a usage error "granum CMD: option '--x' needs
 * an argument" and the parsing goes on; an unknown option prints "granum
 * CMD: unknown option '--x'" and the --help hint and exits 2 at once (what
 * follows it cannot be read right).  getopt's own messages are off. */
int cli_getopt(cli_ctx *c, int argc, char *const *argv, const char *optstring,
               const struct option *longopts);
/* The index of column `name` of an open table reader; else prints
 * "granum CMD: LABEL: no column 'NAME' (columns: a b c); HINT" (hint may be
 * NULL) -- or "LABEL: empty input: no line of column names" when the input
 * has no line at all -- and returns -1. */
long cli_find_column(const cli_ctx *c, const gn_table_reader *r,
                     const char *label, const char *name, const char *hint);
/* gn_table_reader_open(r, path, label): GN_OK, or its status after the
 * error is printed (cli_input_error). */
int cli_table_reader_open(const cli_ctx *c, gn_table_reader **r,
                          const char *path, const char *label);

/* The shortest of %.15g, %.16g, %.17g that reads back as v, into buf
 * (len >= 32): parameters and kept input values show as given (0.6453,
 * not 0.64529999999999998) and still round-trip. */
void cli_format_double(char *buf, size_t len, double v);
/* The same in a buffer of its own, so that one printf can take several:
 * gn_table_comment(w, "a = %s b = %s", cli_num(a).s, cli_num(b).s). */
typedef struct {
  char s[32];
} cli_numbuf;
cli_numbuf cli_num(double x);

/* ---- the snapshot loop (tools/loop.c) ------------------------------------
 * What every subcommand that reads DEM dumps shares: the FILE operands
 * (none or "-" = stdin), the reader options of CLI_INPUT_LONGOPTS, one
 * reader per file in turn, one callback per snapshot, a progress line,
 * and the reporting of an error: "granum CMD: FILE:LINE: message" on
 * stderr, and -- when the command writes a table -- a last table line
 *   # incomplete: error after N snapshots: FILE:LINE: message
 * so that rows already on stdout say that they stop short.  A command:
 *
 *   static int row(void *user, const gn_snapshot *s,
 *                  const cli_loop_pos *pos, gn_errctx *e)
 *   { ... gn_table_cell_double(w, ...); return gn_table_endrow(w) ... }
 *
 *   cli_loop L;  cli_loop_init(&L);            // before getopt
 *   ... if (cli_input_option(&c, &L.in, opt, optarg)) continue; ...
 *   cli_loop_files(&c, &L, argc - optind, argv + optind);  // after getopt,
 *   if (c.nerrors) return cli_usage_exit(&c);  // before this check
 *   gn_table_writer *w = cli_table_open(&c, &out);   // "#" lines, columns
 *   L.table = w;  L.progress = CLI_PROGRESS_AUTO;
 *   int status = cli_loop_run(&c, &L, row, &my_ctx);
 *   return cli_table_close(&c, &w, status);    // -o FILE only when status 0
 *
 * The snapshot is valid during the callback only (its memory is reused for
 * the next one). */
typedef struct {
  const char *label; /* the file being read: its path, "<stdin>" for "-" */
  int file;          /* its index among the operands (0 for stdin) */
  long index;        /* snapshots handed to the callback before this one */
  long file_index;   /* the same, counted in this file */
} cli_loop_pos;

/* The callback: GN_OK to go on, CLI_LOOP_STOP to end the loop with
 * success (e.g. after the first snapshot), or a negative GN_E* status with
 * the message in e (e->file empty = the current file's label is filled
 * in; GN_EDOM -- a property of the input such as a box of no volume --
 * is reported as bad input, exit 1). */
typedef int (*cli_loop_fn)(void *user, const gn_snapshot *s,
                           const cli_loop_pos *pos, gn_errctx *e);
enum { CLI_LOOP_STOP = 2 }; /* not GN_OK (0) nor GN_EOF (1) */
/* From a cli_loop_work_fn of a loop reading in blocks (cli_loop.block):
 * read this snapshot again whole and call again; the loop reads every
 * later snapshot whole (block 0).  Only when cli_loop_rereadable. */
enum { CLI_LOOP_WHOLE = 3 };
enum { CLI_PROGRESS_AUTO = -1 }; /* a progress line when stderr is a tty */
/* The progress lines' clock: seconds of CLOCK_MONOTONIC. */
double cli_now(void);
/* Put line (n characters) over the progress line on stderr: "\r", the
 * line, blanks over what the last one (*width characters) leaves; *width
 * becomes n. */
void cli_progress_line(const char *line, int n, int *width);

typedef struct {
  gn_io_reader_opts in; /* -F, --contacts, --map, --preset (and .dedup) */
  int nfiles;           /* the operands; 0 = read stdin */
  char **files;
  /* set by cli_loop_files: the contact file of each operand (a series:
   * the --contacts files, wildcards expanded, paired one to one in step
   * order), or NULL for in.path2 alone */
  char **contacts;
  /* a wildcard that matched no file (cli_loop_run reports it) */
  const char *nomatch;
  int progress;           /* 0 none [default], 1 always, CLI_PROGRESS_AUTO:
                           * "\rgranum CMD: N snapshots, step S" on stderr
                           * at most every 0.5 s, ", done" at the end */
  int allow_empty;        /* 0 [default]: an input without a snapshot is an
                           * error "FILE: no snapshot in the input"; 1: not */
  gn_table_writer *table; /* where "# incomplete: ..." goes, or NULL */
  /* > 0: each snapshot read by gn_io_reader_next_blocks, its contacts in
   * blocks of this size to block_fn(block_user, ...) before the callback
   * sees the snapshot (with its last block only); 0 [default]: whole */
  size_t block;
  gn_io_block_fn block_fn;
  void *block_user;
  /* --walls FILE, --walls-keys KEYS (state, cg): wall contacts of a
   * second local stream (gn_io_walls_*) appended to each snapshot before
   * the callback sees it; the snapshots then read whole, on one thread */
  const char *walls, *walls_keys;
  /* --walls as a series (a quoted wildcard matching several files, one per
   * step, as LIGGGHTS's dump local ... * writes them): walls_files[f] is
   * read beside files[f], paired by the step in the names
   * (cli_loop_files); NULL for one wall file */
  char **walls_files;
  long nsnap;    /* out: snapshots the callback accepted */
  size_t merged; /* out: contact listings dropped (--dedup) */
  /* internal: the first snapshot of the previous file (pieces_check) */
  const char *cmd;
  int pf_have, pf_warned;
  long pf_step;
  gn_box pf_box;
} cli_loop;

void cli_loop_init(cli_loop *L);
/* 1 when every input of L (its files and contact files) is a regular
 * file, so that a snapshot can be read again (CLI_LOOP_WHOLE); 0 for
 * stdin, a pipe, or a file that cannot be stat'ed. */
int cli_loop_rereadable(const cli_loop *L);
/* "granum CMD: warning: " and the message on stderr, on a line of its own
 * after a progress line (during cli_loop_run / cli_loop_run_jobs). */
void cli_loop_warning(const cli_loop *L, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* --walls, --walls-keys (CLI_WALLS_LONGOPTS): their help lines; 1 when
 * opt was one of them (kept in L). */
void cli_walls_help(FILE *fp);
int cli_walls_option(cli_loop *L, int opt, const char *arg);
/* The option loop of a dump-reading, table-writing command (state,
 * particles, polar, cg): cli_getopt's next option that is not one they
 * share, -1 at the end.  Shared: cli_output_option's (kept in out),
 * cli_input_option's (L->in), cli_walls_option's (L; for the commands
 * whose longopts have CLI_WALLS_LONGOPTS), -h (usage(stdout)) and -V.
 * After -h or -V it returns -1 with *done the exit status the command ends
 * with (0); else *done is left as it was (-1 before the loop). */
int cli_dump_getopt(cli_ctx *c, int argc, char **argv, const char *optstring,
                    const struct option *longopts, cli_output *out, cli_loop *L,
                    void (*usage)(FILE *), int *done);
/* Take the operands (argc - optind, argv + optind).  An operand or a
 * --contacts argument with a wildcard (* ? [) that names no file is
 * expanded (glob(3)) in natural order -- digit runs compared as numbers, so
 * that LAMMPS's `dump ... atoms.*.dump` series comes in step order.  With
 * several particle files, the --contacts files (repeated options and
 * expanded wildcards) pair with them one to one, both lists taken in
 * natural order (so atoms.*.dump expanded by the shell is in step order
 * too); different numbers of files are a usage error naming the first
 * file without a partner; the reader checks that the steps agree. */
void cli_loop_files(cli_ctx *c, cli_loop *L, int nfiles, char **files);
/* The end of a command's option parsing: the operands after the options
 * (argv[optind] ...) as L's files, then the exit status of the usage errors
 * collected (cli_usage_exit) when there are any, else -1 (go on). */
int cli_loop_args(cli_ctx *c, cli_loop *L, int argc, char **argv);
/* Read every snapshot of every file in turn and call fn on each; stops at
 * the first error (reported as above).  Returns the exit status: 0, 1 bad
 * input or I/O, 3 numerical failure (cli_exit_status of the error). */
int cli_loop_run(const cli_ctx *c, cli_loop *L, cli_loop_fn fn, void *user);

/* The same loop with the work of a snapshot split in two: work(user,
 * worker, s, result, e) computes into result (result_size bytes) on one of
 * `jobs` threads (worker in [0, jobs): the index of its own workspace; it
 * must touch nothing shared), emit(user, s, pos, result, e) takes the
 * results on the calling thread in snapshot order (writes the rows).  One
 * file or stdin: the calling thread reads, at most 2 jobs snapshots in
 * memory; several files (a series): each thread takes the next file and
 * reads it with its own reader (HDF5 calls one thread at a time), at most
 * 3 jobs snapshots in memory.  Errors, the --dedup notes and
 * the "# incomplete:" line as cli_loop_run: an error in snapshot k (read,
 * work or emit) leaves the rows of the snapshots before k, none after.
 * jobs 1: no thread, the same calls in turn. */
typedef int (*cli_loop_work_fn)(void *user, int worker, const gn_snapshot *s,
                                void *result, gn_errctx *e);
typedef int (*cli_loop_emit_fn)(void *user, const gn_snapshot *s,
                                const cli_loop_pos *pos, void *result,
                                gn_errctx *e);
int cli_loop_run_jobs(const cli_ctx *c, cli_loop *L, int jobs,
                      size_t result_size, cli_loop_work_fn work,
                      cli_loop_emit_fn emit, void *user);

#endif /* GN_CLI_H */
