/* granum-convert.c -- `granum convert`: copy the snapshots of a DEM dump in
 * any format granum reads into granum's native text format or its HDF5
 * layout (granum-convert(1), granum-dump(5)).  One snapshot in memory at a
 * time; a named output appears only when every snapshot was converted. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_io.h>

typedef struct {
  cli_loop loop;      /* the dump options and FILE operands */
  const char *output; /* NULL = stdout */
  gn_io_format to;    /* GN_IO_FORMAT_AUTO: from the output name */
  int verbose;
} convert_opts;

static int
usage(void)
{
  char titles[256];
  printf("Usage: granum convert [OPTIONS] [FILE...]\n"
         "granum convert: copy the snapshots of a DEM dump into granum's\n"
         "native text format, its HDF5 layout or H5MD, one snapshot at a\n"
         "time.\n"
         "Formats read: %s.\nFILE - or none reads stdin.\n"
         "\n",
         cli_format_titles(titles, sizeof titles));
  printf("Output:\n"
         "  -o, --output FILE      write to FILE (default: stdout; HDF5 and "
         "H5MD\n"
         "                         need FILE)\n"
         "  -t, --to native|h5md|hdf5 output format [h5md when FILE ends in\n"
         "                         .h5md, hdf5 in .h5 or .hdf5, else "
         "native]\n"
         "  -v, --verbose          a summary line on stderr at the end\n"
         "      --progress         a progress line on stderr [when a "
         "terminal]\n"
         "  -h, --help             print this help and exit\n"
         "  -V, --version          print the version and exit\n"
         "Input:\n");
  cli_input_help(stdout);
  cli_walls_help(stdout);
  printf("\n"
         "The output is complete only on success: a named FILE is written\n"
         "beside its place and renamed into it after the last snapshot.\n"
         "A LAMMPS file name with %% reads the per-processor files %% = 0, 1,\n"
         "...; gzip'ed files are read as they are.\n"
         "Exit status: 0 converted, 1 bad input or I/O (FILE:LINE message;\n"
         "no output file left), 2 usage error.\n"
         "See granum-convert(1) and granum-dump(5).\n");
  return CLI_EXIT_OK;
}

typedef struct {
  gn_io_writer *w;
  const char *out;     /* its name for messages */
  size_t npart, ncont; /* the totals for --verbose */
  long nunread;        /* snapshots whose contacts were not read */
} convert_job;

/* Write one snapshot (a cli_loop_fn). */
static int
put(void *user, const gn_snapshot *s, const cli_loop_pos *pos, gn_errctx *e)
{
  (void)pos;
  convert_job *job = user;
  int rc = gn_io_writer_put(job->w, s, e);
  if (rc != GN_OK && !e->file[0]) /* the output's error, not the input's */
    snprintf(e->file, sizeof e->file, "%s", job->out);
  job->npart += s->n;
  job->ncont += s->m;
  job->nunread += (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD) != 0;
  return rc;
}

/* 1 when name is a format of the registry that granum writes. */
static int
writable(const char *name, gn_io_format *to)
{
  gn_io_format f;
  for (size_t k = 0; k < gn_io_format_count(); k++)
    if (gn_io_format_parse(name, &f) == GN_OK && gn_io_format_get(k)->fmt == f
        && gn_io_format_get(k)->writable) {
      *to = f;
      return 1;
    }
  return 0;
}

int
main_convert(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "convert", argc, argv);
  convert_opts o;
  memset(&o, 0, sizeof o);
  cli_loop_init(&o.loop);
  o.loop.progress = CLI_PROGRESS_AUTO; /* --progress: always */
  o.to = GN_IO_FORMAT_AUTO;
  static const struct option longopts[]
      = { { "output", required_argument, NULL, 'o' },
          { "to", required_argument, NULL, 't' },
          { "verbose", no_argument, NULL, 'v' },
          { "progress", no_argument, NULL, 'P' },
          { "help", no_argument, NULL, 'h' },
          { "version", no_argument, NULL, 'V' },
          CLI_INPUT_LONGOPTS,
          CLI_WALLS_LONGOPTS,
          { NULL, 0, NULL, 0 } };
  int opt;
  while ((opt = cli_getopt(&c, argc, argv, "o:t:vhVF:", longopts)) != -1) {
    if (cli_input_option(&c, &o.loop.in, opt, optarg)
        || cli_walls_option(&o.loop, opt, optarg))
      continue;
    switch (opt) {
    case 'o':
      o.output = strcmp(optarg, "-") ? optarg : NULL;
      break;
    case 't':
      if (!writable(optarg, &o.to)) {
        char list[256] = "";
        for (size_t k = 0, n = 0; k < gn_io_format_count(); k++)
          if (gn_io_format_get(k)->writable)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%s",
                                  n ? " or " : "", gn_io_format_get(k)->name);
        cli_usage(&c, "--to: '%s' is not %s", optarg, list);
      }
      break;
    case 'v':
      o.verbose = 1;
      break;
    case 'P':
      o.loop.progress = 1;
      break;
    case 'h':
      return usage();
    case 'V':
      return cli_version(&c);
    default:
      c.nerrors++;
      break;
    }
  }
  cli_loop_files(&c, &o.loop, argc - optind, argv + optind);
  if (o.to == GN_IO_FORMAT_AUTO)
    o.to = gn_io_format_for_output(o.output);
  if (o.to == GN_IO_FORMAT_HDF5 && !o.output)
    cli_usage(&c, "HDF5 output needs a file: -o FILE");
  if (c.nerrors)
    return cli_usage_exit(&c);

  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_writer *w;
  int rc = gn_io_writer_open(&w, o.to, o.output, &e);
  if (rc != GN_OK) {
    cli_input_error(&c, &e);
    return cli_exit_status(rc);
  }
  if (o.loop.in.dedup) {
    /* say in the output that it is not the input's contacts as listed */
    rc = gn_io_writer_comment(w,
                              "granum convert --dedup: a contact pair listed "
                              "twice in a snapshot is kept once (its first "
                              "listing)",
                              &e);
    if (rc != GN_OK) {
      cli_input_error(&c, &e);
      gn_io_writer_close(&w, 0, NULL);
      return cli_exit_status(rc);
    }
  }
  convert_job job = { w, o.output ? o.output : "<stdout>", 0, 0, 0 };
  int status = cli_loop_run(&c, &o.loop, put, &job);
  gn_errctx ec;
  gn_errctx_clear(&ec);
  rc = gn_io_writer_close(&w, status == CLI_EXIT_OK, &ec);
  if (rc != GN_OK && status == CLI_EXIT_OK) {
    cli_input_error(&c, &ec);
    status = cli_exit_status(rc);
  }
  /* no output format can say "contacts not read": they read back as none */
  if (status == CLI_EXIT_OK && job.nunread > 0)
    fprintf(stderr,
            "granum convert: note: the contacts of %ld of %ld snapshots were "
            "not read (an atom dump without --contacts): written without "
            "contacts, which reads back as a packing without any; give the "
            "contact dump with --contacts FILE\n",
            job.nunread, o.loop.nsnap);
  if (status == CLI_EXIT_OK && o.verbose) {
    fprintf(stderr,
            "granum convert: %ld snapshots, %zu particles, %zu contacts "
            "-> %s (%s)",
            o.loop.nsnap, job.npart, job.ncont, o.output ? o.output : "stdout",
            gn_io_format_name(o.to));
    if (o.loop.in.dedup)
      fprintf(stderr, "; %zu repeated contact listings dropped (--dedup)",
              o.loop.merged);
    fputc('\n', stderr);
  }
  return status;
}
