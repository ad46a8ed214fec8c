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
  gn_io_reader_opts in;
  const char *output; /* NULL = stdout */
  gn_io_format to;    /* GN_IO_FORMAT_AUTO: from the output name */
  int verbose;
} convert_opts;

static int
usage(void)
{
  printf("Usage: granum convert [OPTIONS] [FILE...]\n"
         "granum convert: copy DEM dump snapshots (native, LAMMPS, LIGGGHTS,\n"
         "MercuryDPM, HDF5) into granum's native text format or its HDF5\n"
         "layout, one snapshot at a time.  FILE - or none reads stdin.\n"
         "\n"
         "Output:\n"
         "  -o, --output FILE      write to FILE (default: stdout; HDF5 "
         "needs FILE)\n"
         "  -t, --to native|hdf5   output format [hdf5 when FILE ends in .h5 "
         "or\n"
         "                         .hdf5, else native]\n"
         "  -v, --verbose          a summary line on stderr at the end\n"
         "  -h, --help             print this help and exit\n"
         "  -V, --version          print the version and exit\n"
         "Input:\n" CLI_INPUT_HELP "\n"
         "The output is complete only on success: a named FILE is written\n"
         "beside its place and renamed into it after the last snapshot.\n"
         "A LAMMPS file name with %% reads the per-processor files %% = 0, 1,\n"
         "...; gzip'ed files are read as they are.\n"
         "Exit status: 0 converted, 1 bad input or I/O (FILE:LINE message;\n"
         "no output file left), 2 usage error.\n"
         "See granum-convert(1) and granum-dump(5).\n");
  return CLI_EXIT_OK;
}

int
main_convert(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "convert", argc, argv);
  convert_opts o;
  memset(&o, 0, sizeof o);
  gn_io_reader_opts_init(&o.in);
  o.to = GN_IO_FORMAT_AUTO;
  static const struct option longopts[]
      = { { "output", required_argument, NULL, 'o' },
          { "to", required_argument, NULL, 't' },
          { "verbose", no_argument, NULL, 'v' },
          { "help", no_argument, NULL, 'h' },
          { "version", no_argument, NULL, 'V' },
          CLI_INPUT_LONGOPTS,
          { NULL, 0, NULL, 0 } };
  int opt;
  while ((opt = getopt_long(argc, argv, "o:t:vhVF:", longopts, NULL)) != -1) {
    if (cli_input_option(&c, &o.in, opt, optarg))
      continue;
    switch (opt) {
    case 'o':
      o.output = strcmp(optarg, "-") ? optarg : NULL;
      break;
    case 't':
      if (!strcmp(optarg, "native"))
        o.to = GN_IO_FORMAT_NATIVE;
      else if (!strcmp(optarg, "hdf5"))
        o.to = GN_IO_FORMAT_HDF5;
      else
        cli_usage(&c, "--to: '%s' is not native or hdf5", optarg);
      break;
    case 'v':
      o.verbose = 1;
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
  int nfiles = argc - optind;
  if (o.in.path2 && nfiles > 1)
    cli_usage(&c, "--contacts goes with one particle file, not %d", nfiles);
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
  gn_snapshot s;
  gn_snapshot_init(&s);
  int status = CLI_EXIT_OK;
  size_t nsnap = 0, npart = 0, ncont = 0;
  for (int f = 0; f < (nfiles ? nfiles : 1) && status == CLI_EXIT_OK; f++) {
    gn_io_reader_opts in = o.in;
    in.path = nfiles ? argv[optind + f] : "-";
    gn_io_reader *rd;
    if ((rc = gn_io_reader_open(&rd, &in, &e)) != GN_OK) {
      cli_input_error(&c, &e);
      status = cli_exit_status(rc);
      break;
    }
    while ((rc = gn_io_reader_next(rd, &s, &e)) == GN_OK) {
      if ((rc = gn_io_writer_put(w, &s, &e)) != GN_OK)
        break;
      nsnap++;
      npart += s.n;
      ncont += s.m;
    }
    if (rc != GN_EOF) {
      cli_input_error(&c, &e);
      status = cli_exit_status(rc);
    }
    gn_io_reader_close(&rd);
  }
  gn_snapshot_free(&s);
  gn_errctx ec;
  gn_errctx_clear(&ec);
  rc = gn_io_writer_close(&w, status == CLI_EXIT_OK, &ec);
  if (rc != GN_OK && status == CLI_EXIT_OK) {
    cli_input_error(&c, &ec);
    status = cli_exit_status(rc);
  }
  if (status == CLI_EXIT_OK && o.verbose)
    fprintf(stderr,
            "granum convert: %zu snapshots, %zu particles, %zu contacts "
            "-> %s (%s)\n",
            nsnap, npart, ncont, o.output ? o.output : "stdout",
            gn_io_format_name(o.to));
  return status;
}
