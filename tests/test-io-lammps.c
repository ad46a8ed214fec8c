/* test-io-lammps.c -- the LAMMPS/LIGGGHTS dump reader (lib/io/lammps.c).
 *
 * References:
 *  - tests/data/lammps/{hooke,granular}-*.dump.gz were written by LAMMPS
 *    29Sep2021 (Debian's lmp) from in.hooke / in.granular in that
 *    directory; hooke.thermo / granular.thermo hold LAMMPS's own
 *    `compute pressure NULL virial` of the same step.  The virial
 *    (1/V) sum_c f_c (x) l_c over the contacts the reader returns must equal
 *    it: this checks the preset's columns, the sign of the force (on id1)
 *    and of the branch vector (id2 -> id1, minimum image across the
 *    periodic box).
 *    hookemp-*.{0,1}.dump.gz: the same scene run on 2 MPI ranks with
 *    per-processor dumps (in.hookemp), read through the '%' pattern.
 *    tri-*: a triclinic periodic box with tilts xy, xz, yz, five snapshots
 *    on 2 ranks, wrapped + image flags and unwrapped atoms, dump local
 *    without branch vector (in.triclinic, tri.virial); contact counts from
 *    tests/gen/lammps-triclinic.py.
 *  - hand-made dumps below, whose every value is set by hand (a contact
 *    across a periodic boundary, a neighbour pair that does not touch, a
 *    tilted box with scaled coordinates, unwrapped coordinates with their
 *    images, LIGGGHTS pair/gran/local columns).
 *  - the bad-input cases of the issue, each with its expected file, line
 *    and message.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <zlib.h>

#include <granum/gn_io.h>
#include <granum/gn_state.h>
#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

static char tmpdir[256];
static char data[512];

static const char *
tmp(const char *name)
{
  return tu_path(tmpdir, name);
}

static void
put_gz(const char *path, const char *text)
{
  gzFile g = gzopen(path, "wb");
  if (!g)
    exit(99);
  gzputs(g, text);
  gzclose(g);
}

/* sigma_ab = (1/V) sum f_a l_b; LAMMPS's pxy = (1/V) sum l_x f_y etc. */
static void
virial(const gn_snapshot *s, double p[6])
{
  double S[3][3] = { { 0 } };
  for (size_t c = 0; c < s->m; c++)
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        S[a][b] += s->f[3 * c + a] * s->branch[3 * c + b];
  double V = gn_box_volume(&s->box);
  p[0] = S[0][0] / V;
  p[1] = S[1][1] / V;
  p[2] = S[2][2] / V;
  p[3] = S[1][0] / V; /* pxy = sum delx*fy */
  p[4] = S[2][0] / V; /* pxz = sum delx*fz */
  p[5] = S[2][1] / V; /* pyz = sum dely*fz */
}

static void
real_run(const char *name, const char *preset, int pieces)
{
  char atoms[600], pairs[600], thermo[600];
  snprintf(atoms, sizeof atoms, "%s/%s-atoms.%sdump.gz", data, name,
           pieces ? "%." : "");
  snprintf(pairs, sizeof pairs, "%s/%s-pairs.%sdump.gz", data, name,
           pieces ? "%." : "");
  snprintf(thermo, sizeof thermo, "%s/%s.thermo", data, name);
  double ref[6], vol;
  long step;
  FILE *f = fopen(thermo, "r");
  int nread = 0;
  if (f) {
    char hdr[256];
    if (fgets(hdr, sizeof hdr, f))
      nread = fscanf(f, "%ld %lf %lf %lf %lf %lf %lf %lf", &step, &ref[0],
                     &ref[1], &ref[2], &ref[3], &ref[4], &ref[5], &vol);
    fclose(f);
  }
  if (!tap_ok(nread == 8, "%s: LAMMPS thermo reference read", name))
    return;
  gn_io_reader *r;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = tu_open_lammps(&r, atoms, pairs, preset, NULL, &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(r, &s, &e);
  if (!tap_ok(rc == GN_OK, "%s: snapshot read (%s)", name, e.msg))
    return;
  tap_ok(s.step == step && s.n == 27 && s.m == 81,
         "%s: step %ld, %zu atoms, %zu contacts (27 on a 3^3 lattice, 81)",
         name, s.step, s.n, s.m);
  tap_ok(fabs(gn_box_volume(&s.box) - vol) == 0 && s.box.periodic[0]
             && s.box.periodic[1] && s.box.periodic[2],
         "%s: periodic box of volume %g", name, vol);
  double p[6];
  virial(&s, p);
  double worst = 0;
  for (int k = 0; k < 6; k++) {
    double d = fabs(p[k] - ref[k]) / fabs(ref[0]);
    worst = d > worst ? d : worst;
  }
  tap_ok(worst < 1e-13,
         "%s: (1/V) sum f (x) l = LAMMPS compute pressure NULL virial "
         "(max rel. diff %.2g, < 1e-13)",
         name, worst);
  int delta_ok
      = (s.has & GN_SNAPSHOT_HAS_DELTA) && (s.has & GN_SNAPSHOT_HAS_FT);
  double fn_dot_l = 0, bl = 0;
  for (size_t c = 0; c < s.m && delta_ok; c++) {
    delta_ok &= s.delta[c] > 0 && s.delta[c] < 0.1;
    double fn[3], l = 0, dot = 0;
    for (int d = 0; d < 3; d++) {
      fn[d] = s.f[3 * c + d] - s.ft[3 * c + d];
      dot += fn[d] * s.branch[3 * c + d];
      l += s.branch[3 * c + d] * s.branch[3 * c + d];
    }
    fn_dot_l = fmin(fn_dot_l, dot);
    /* |l| = r_i + r_j - delta */
    double want = s.r[s.i[c]] + s.r[s.j[c]] - s.delta[c];
    bl = fmax(bl, fabs(sqrt(l) - want));
  }
  tap_ok(delta_ok && fn_dot_l >= 0 && bl < 1e-14,
         "%s: overlaps in (0, 0.1), normal force repulsive along l, "
         "|l| = r1 + r2 - delta (%.2g)",
         name, bl);
  if (!strcmp(name, "granular")) {
    /* the dump's branch vector (p10..p12) against the minimum image */
    double worst_l = 0;
    for (size_t c = 0; c < s.m; c++) {
      double d[3];
      gn_box_min_image(&s.box, s.x + 3 * s.i[c], s.x + 3 * s.j[c], d);
      for (int k = 0; k < 3; k++)
        worst_l = fmax(worst_l, fabs(d[k] - s.branch[3 * c + k]));
    }
    tap_ok(worst_l < 1e-14, "granular: p10..p12 = minimum image x1 - x2 (%.2g)",
           worst_l);
  }
  rc = gn_io_reader_next(r, &s, &e);
  tap_ok(rc == GN_EOF, "%s: then end of input", name);
  gn_io_reader_close(&r);
  gn_snapshot_free(&s);
}

/* tests/data/lammps/tri-*: a periodic triclinic box with all three tilts
 * (in.triclinic, LAMMPS 29Sep2021 on 2 MPI ranks): five snapshots, each at
 * a `run 0`, of wrapped atoms with image flags split per processor, the
 * same atoms unwrapped (xu yu zu, one file), and a per-processor dump
 * local without branch vector nor `cutoff radius`.  References: LAMMPS's
 * compute pressure NULL virial of each snapshot (tri.virial), and the
 * contact counts of tests/gen/lammps-triclinic.py (rows with dist < r1 +
 * r2, counted in Python from the dumps). */
static void
triclinic_run(void)
{
  static const long want_m[5] = { 17, 20, 18, 15, 14 };
  char atoms[600], unwrapped[600], pairs[600], vname[600];
  snprintf(atoms, sizeof atoms, "%s/tri-atoms.%%.dump.gz", data);
  snprintf(unwrapped, sizeof unwrapped, "%s/tri-unwrapped.dump.gz", data);
  snprintf(pairs, sizeof pairs, "%s/tri-pairs.%%.dump.gz", data);
  snprintf(vname, sizeof vname, "%s/tri.virial", data);
  long vstep[5];
  double ref[5][6], vol[5];
  int nv = 0;
  FILE *f = fopen(vname, "r");
  while (f && nv < 5
         && fscanf(f, "%ld %lf %lf %lf %lf %lf %lf %lf", &vstep[nv],
                   &ref[nv][0], &ref[nv][1], &ref[nv][2], &ref[nv][3],
                   &ref[nv][4], &ref[nv][5], &vol[nv])
                == 8)
    nv++;
  if (f)
    fclose(f);
  if (!tap_ok(nv == 5, "triclinic: 5 LAMMPS virial rows read"))
    return;
  gn_io_reader *rw = NULL, *ru = NULL;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot sw, su;
  gn_snapshot_init(&sw);
  gn_snapshot_init(&su);
  int rc = tu_open_lammps(&rw, atoms, pairs, "lammps-hooke", NULL, &e);
  if (rc == GN_OK)
    rc = tu_open_lammps(&ru, unwrapped, pairs, "lammps-hooke", NULL, &e);
  if (!tap_ok(rc == GN_OK, "triclinic: readers open (%s)", e.msg)) {
    gn_io_reader_close(&rw);
    return;
  }
  double worst_w = 0, worst_u = 0, worst_l = 0, worst_x = 0;
  int steps_ok = 1, counts_ok = 1, inside = 1, nimg = 0, k;
  for (k = 0; k < 5; k++) {
    if ((rc = gn_io_reader_next(rw, &sw, &e)) != GN_OK
        || (rc = gn_io_reader_next(ru, &su, &e)) != GN_OK)
      break;
    steps_ok &= sw.step == vstep[k] && su.step == vstep[k] && sw.n == 90
                && su.n == 90 && gn_box_volume(&sw.box) == vol[k];
    counts_ok &= (long)sw.m == want_m[k] && (long)su.m == want_m[k];
    double p[6], q[6];
    virial(&sw, p);
    virial(&su, q);
    for (int c = 0; c < 6; c++) {
      worst_w = fmax(worst_w, fabs(p[c] - ref[k][c]) / fabs(ref[k][0]));
      worst_u = fmax(worst_u, fabs(q[c] - ref[k][c]) / fabs(ref[k][0]));
    }
    /* the minimum-image branch vector has the length LAMMPS's dist gives:
     * |l| = r1 + r2 - delta */
    for (size_t c = 0; c < sw.m; c++) {
      double l2 = 0;
      for (int d = 0; d < 3; d++)
        l2 += sw.branch[3 * c + d] * sw.branch[3 * c + d];
      worst_l = fmax(
          worst_l,
          fabs(sqrt(l2) - (sw.r[sw.i[c]] + sw.r[sw.j[c]] - sw.delta[c])));
    }
    /* x + A ix + B iy + C iz: the unwrapped position, the same from
     * LAMMPS's own wrapped x and image flags and from granum's wrapping
     * of xu; granum's wrapped x lies in the cell (fractional in [0, 1)) */
    const gn_box *b = &su.box;
    double L[3]
        = { b->hi[0] - b->lo[0], b->hi[1] - b->lo[1], b->hi[2] - b->lo[2] };
    for (size_t i = 0; i < su.n && (su.has & GN_SNAPSHOT_HAS_IMAGE); i++) {
      size_t iw = gn_snapshot_find(&sw, su.id[i]);
      if (iw == GN_SNAPSHOT_NO_PARTICLE) {
        inside = 0;
        continue;
      }
      const int *a = sw.image + 3 * iw, *u = su.image + 3 * i;
      nimg += a[0] != 0 || a[1] != 0 || a[2] != 0;
      const double *xw = sw.x + 3 * iw, *xu = su.x + 3 * i;
      double dw[3]
          = { xw[0] + a[0] * L[0] + a[1] * b->xy + a[2] * b->xz,
              xw[1] + a[1] * L[1] + a[2] * b->yz, xw[2] + a[2] * L[2] };
      double du[3]
          = { xu[0] + u[0] * L[0] + u[1] * b->xy + u[2] * b->xz,
              xu[1] + u[1] * L[1] + u[2] * b->yz, xu[2] + u[2] * L[2] };
      for (int d = 0; d < 3; d++)
        worst_x = fmax(worst_x, fabs(dw[d] - du[d]));
      double sc = (xu[2] - b->lo[2]) / L[2];
      double sb = (xu[1] - b->lo[1] - sc * b->yz) / L[1];
      double sa = (xu[0] - b->lo[0] - sb * b->xy - sc * b->xz) / L[0];
      inside &= sa >= 0 && sa < 1 && sb >= 0 && sb < 1 && sc >= 0 && sc < 1;
    }
    inside
        &= (su.has & GN_SNAPSHOT_HAS_IMAGE) && (sw.has & GN_SNAPSHOT_HAS_IMAGE);
  }
  tap_ok(k == 5 && steps_ok,
         "triclinic: 5 snapshots of 90 atoms at LAMMPS's steps and volume, "
         "from both atom dumps (%s)",
         k < 5 ? e.msg : "");
  tap_ok(counts_ok,
         "triclinic: contacts per snapshot 17 20 18 15 14 (ITEM: NUMBER OF "
         "changes; neighbour rows with dist >= r1 + r2 dropped)");
  tap_ok(worst_w < 1e-13 && worst_u < 1e-13,
         "triclinic: (1/V) sum f (x) l with the minimum image = LAMMPS "
         "compute pressure NULL virial, all 6 components, wrapped %.2g, "
         "unwrapped %.2g (< 1e-13)",
         worst_w, worst_u);
  tap_ok(worst_l < 1e-13, "triclinic: |l| = LAMMPS's dist (%.2g)", worst_l);
  tap_ok(nimg > 0 && worst_x < 1e-12 && inside,
         "triclinic: xu wrapped into the tilted cell with its images gives "
         "LAMMPS's unwrapped position x + image (%d atoms with images; "
         "%.2g)",
         nimg, worst_x);
  rc = gn_io_reader_next(rw, &sw, &e);
  tap_ok(rc == GN_EOF, "triclinic: then end of input (%s)",
         rc == GN_EOF ? "" : e.msg);
  gn_io_reader_close(&rw);
  gn_io_reader_close(&ru);
  gn_snapshot_free(&sw);
  gn_snapshot_free(&su);
}

/* ---------------------------------------------------------------- hand */

static const char *hand_atoms
    = "ITEM: UNITS\nlj\n"
      "ITEM: TIME\n0.25\n"
      "ITEM: TIMESTEP\n100\n"
      "ITEM: NUMBER OF ATOMS\n4\n"
      "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id type x y z radius vx vy vz mass ix iy iz\n"
      "1 1 0.5 5 5 0.6 1 2 3 2.5 0 0 0\n"
      "2 1 9.5 5 5 0.6 0 0 0 2.5 -1 0 0\n"
      "3 2 0.5 6 5 0.5 0 0 0 1.5 0 0 0\n"
      "7 2 0.5 5 7 0.5 0 0 0 1.5 0 0 1\n"
      "ITEM: TIMESTEP\n200\n"
      "ITEM: NUMBER OF ATOMS\n2\n"
      "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 11 1\n0 10 0\n0 10 0\n"
      "ITEM: ATOMS id xs ys zs diameter\n"
      "1 0.05 0.02 0.5 1.2\n"
      "2 0.05 0.96 0.5 1.2\n"
      "ITEM: TIMESTEP\n300\n"
      "ITEM: NUMBER OF ATOMS\n2\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id xu yu zu radius\n"
      "1 20.5 5 5 0.6\n"
      "2 -0.5 5 5 0.6\n";

/* pairs: (1,2) across x, (1,3) touching, (1,7) a neighbour at distance 2 */
static const char *hand_pairs
    = "ITEM: TIMESTEP\n100\n"
      "ITEM: NUMBER OF ENTRIES\n3\n"
      "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
      "ITEM: ENTRIES c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n"
      "1 2 1.0 3.5 0.25 -0.125\n"
      "3 1 1.0 0 -2 0\n"
      "1 7 2.0 0 0 0\n"
      "ITEM: TIMESTEP\n200\n"
      "ITEM: NUMBER OF ENTRIES\n1\n"
      "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 11 1\n0 10 0\n0 10 0\n"
      "ITEM: ENTRIES c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n"
      "2 1 1.0 -1 0 0\n"
      "ITEM: TIMESTEP\n300\n"
      "ITEM: NUMBER OF ENTRIES\n0\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ENTRIES c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n";

static const char *hand_map
    = "id1=c_c[1],id2=c_c[2],dist=c_d,fx=c_f[1],fy=c_f[2],fz=c_f[3]";

/* ------------------------------------------------------- omit_branch */

/* gn_io_reader_opts.omit_branch (issue 15): the same files read with and
 * without it.  With it a dump local without lx ly lz gives no branch array
 * and gn_state_branch must give the reader's minimum image bit for bit
 * (the reference: the reader's own stored branch, without the option),
 * so that gn_state_compute's every sum is the same; a dump with lx ly lz
 * keeps its branch.  Returns the snapshots compared. */
static int
omit_pair(const char *what, const char *atoms, const char *pairs,
          const char *preset, const char *map, int dumped)
{
  gn_io_reader_opts o;
  tu_lammps_opts(&o, atoms, pairs, preset, map);
  gn_io_reader *r0 = NULL, *r1 = NULL;
  gn_errctx e;
  gn_errctx_clear(&e);
  int rc = gn_io_reader_open(&r0, &o, &e);
  o.omit_branch = 1;
  if (rc == GN_OK)
    rc = gn_io_reader_open(&r1, &o, &e);
  if (!tap_ok(rc == GN_OK, "omit_branch %s: readers open (%s)", what, e.msg)) {
    gn_io_reader_close(&r0);
    return 0;
  }
  gn_snapshot s0, s1;
  gn_snapshot_init(&s0);
  gn_snapshot_init(&s1);
  gn_state_work w0 = { 0 }, w1 = { 0 };
  int nsnap = 0, bits_ok = 1, branch_ok = 1, state_ok = 1;
  size_t ncontacts = 0;
  while ((rc = gn_io_reader_next(r0, &s0, &e)) == GN_OK) {
    if ((rc = gn_io_reader_next(r1, &s1, &e)) != GN_OK)
      break;
    nsnap++;
    unsigned want
        = dumped ? s0.has : s0.has & ~(unsigned)GN_SNAPSHOT_HAS_BRANCH;
    bits_ok &= (s0.has & GN_SNAPSHOT_HAS_BRANCH) && s1.has == want
               && s0.m == s1.m && s0.n == s1.n
               && !memcmp(s0.x, s1.x, 3 * s0.n * sizeof *s0.x);
    for (size_t c = 0; c < s0.m && c < s1.m; c++) {
      double l[3];
      branch_ok &= gn_state_branch(&s1, c, l) == 1
                   && !memcmp(l, s0.branch + 3 * c, sizeof l)
                   && s0.i[c] == s1.i[c] && s0.j[c] == s1.j[c];
      ncontacts++;
    }
    gn_state a, b;
    if (gn_state_compute(&s0, NULL, &w0, &a, &e) != GN_OK
        || gn_state_compute(&s1, NULL, &w1, &b, &e) != GN_OK) {
      state_ok = 0;
      continue;
    }
    state_ok
        &= !memcmp(a.sigma, b.sigma, sizeof a.sigma)
           && !memcmp(a.fabric, b.fabric, sizeof a.fabric)
           && !memcmp(a.fabric_v, b.fabric_v, sizeof a.fabric_v)
           && !memcmp(a.sigma_strong, b.sigma_strong, sizeof a.sigma_strong)
           && !memcmp(a.sigma_weak, b.sigma_weak, sizeof a.sigma_weak)
           && !memcmp(a.fabric_strong, b.fabric_strong, sizeof a.fabric_strong)
           && !memcmp(&a.fn_mean, &b.fn_mean, sizeof a.fn_mean)
           && a.n_strong == b.n_strong && a.contacts == b.contacts && a.C == b.C
           && !memcmp(&a.Cstar, &b.Cstar, sizeof a.Cstar) && a.flags == b.flags;
  }
  int ended = rc == GN_EOF && gn_io_reader_next(r1, &s1, &e) == GN_EOF;
  tap_ok(ended && nsnap > 0 && bits_ok,
         "omit_branch %s: %d snapshots, the same particles and contacts, %s "
         "(%s)",
         what, nsnap, dumped ? "the dumped branch kept" : "no branch array",
         ended ? "" : e.msg);
  tap_ok(ncontacts > 0 && branch_ok,
         "omit_branch %s: gn_state_branch = the reader's minimum image bit "
         "for bit, %zu contacts",
         what, ncontacts);
  tap_ok(state_ok,
         "omit_branch %s: gn_state_compute the same bits (stress, fabrics, "
         "sub-networks, <f_n>, C, C*, flags)",
         what);
  gn_state_work_free(&w0);
  gn_state_work_free(&w1);
  gn_io_reader_close(&r0);
  gn_io_reader_close(&r1);
  gn_snapshot_free(&s0);
  gn_snapshot_free(&s1);
  return nsnap;
}

static void
omit_branch(void)
{
  char atoms[600], pairs[600];
  snprintf(atoms, sizeof atoms, "%s/hooke-atoms.dump.gz", data);
  snprintf(pairs, sizeof pairs, "%s/hooke-pairs.dump.gz", data);
  omit_pair("hooke (orthogonal periodic, LAMMPS)", atoms, pairs, "lammps-hooke",
            NULL, 0);
  snprintf(atoms, sizeof atoms, "%s/tri-atoms.%%.dump.gz", data);
  snprintf(pairs, sizeof pairs, "%s/tri-pairs.%%.dump.gz", data);
  omit_pair("tri (triclinic, 2 ranks, LAMMPS)", atoms, pairs, "lammps-hooke",
            NULL, 0);
  snprintf(atoms, sizeof atoms, "%s/granular-atoms.dump.gz", data);
  snprintf(pairs, sizeof pairs, "%s/granular-pairs.dump.gz", data);
  omit_pair("granular (lx ly lz dumped)", atoms, pairs, "lammps-granular", NULL,
            1);
  tu_put(tmp("ob-a.dump"), hand_atoms);
  tu_put(tmp("ob-p.dump"), hand_pairs);
  omit_pair("hand (across x, tilted scaled box, unwrapped)", tmp("ob-a.dump"),
            tmp("ob-p.dump"), NULL, hand_map, 0);
}

/* gn_io_reader_opts.omit_species (issue 15): the hand-made atoms (types 1
 * and 2 in their type column) read with and without it: without it the
 * species are the column's; with it no species array, the type column
 * skipped as an unread one (a type "x7" is then no error, as in any
 * column no field reads; without the option it is refused), and every
 * other array the same bits. */
static void
omit_species(void)
{
  tu_put(tmp("os-a.dump"), hand_atoms);
  tu_put(tmp("os-p.dump"), hand_pairs);
  gn_io_reader_opts o;
  tu_lammps_opts(&o, tmp("os-a.dump"), tmp("os-p.dump"), NULL, hand_map);
  gn_io_reader *r0 = NULL, *r1 = NULL;
  gn_errctx e;
  gn_errctx_clear(&e);
  int rc = gn_io_reader_open(&r0, &o, &e);
  o.omit_species = 1;
  if (rc == GN_OK)
    rc = gn_io_reader_open(&r1, &o, &e);
  gn_snapshot s0, s1;
  gn_snapshot_init(&s0);
  gn_snapshot_init(&s1);
  int ok = rc == GN_OK && gn_io_reader_next(r0, &s0, &e) == GN_OK
           && gn_io_reader_next(r1, &s1, &e) == GN_OK;
  int types = ok && (s0.has & GN_SNAPSHOT_HAS_SPECIES) && s0.n == 4
              && s0.species[0] == 1 && s0.species[2] == 2 && s0.species[3] == 2;
  unsigned want = s0.has & ~(unsigned)GN_SNAPSHOT_HAS_SPECIES;
  int same = ok && s1.has == want && s1.n == s0.n && s1.m == s0.m
             && !memcmp(s0.x, s1.x, 3 * s0.n * sizeof *s0.x)
             && !memcmp(s0.r, s1.r, s0.n * sizeof *s0.r)
             && !memcmp(s0.v, s1.v, 3 * s0.n * sizeof *s0.v)
             && !memcmp(s0.mass, s1.mass, s0.n * sizeof *s0.mass)
             && !memcmp(s0.f, s1.f, 3 * s0.m * sizeof *s0.f)
             && !memcmp(s0.i, s1.i, s0.m * sizeof *s0.i);
  tap_ok(types && same,
         "omit_species: without it the species 1 1 2 2 of the type column; "
         "with it no species, the same positions, radii, velocities, masses "
         "and contacts (%s)",
         e.msg);
  gn_io_reader_close(&r0);
  gn_io_reader_close(&r1);
  /* a type that is no number: refused without the option, skipped with */
  char bad[2048] = "";
  const char *at = strstr(hand_atoms, "\n3 2 0.5 6 5");
  if (at)
    snprintf(bad, sizeof bad, "%.*s\n3 x7%s", (int)(at - hand_atoms),
             hand_atoms, at + 4);
  tu_put(tmp("os-bad.dump"), bad);
  tu_lammps_opts(&o, tmp("os-bad.dump"), tmp("os-p.dump"), NULL, hand_map);
  gn_errctx e0, e1;
  gn_errctx_clear(&e0);
  gn_errctx_clear(&e1);
  int r0rc = gn_io_reader_open(&r0, &o, &e0);
  if (r0rc == GN_OK)
    r0rc = gn_io_reader_next(r0, &s0, &e0);
  o.omit_species = 1;
  int r1rc = gn_io_reader_open(&r1, &o, &e1);
  if (r1rc == GN_OK)
    r1rc = gn_io_reader_next(r1, &s1, &e1);
  tap_ok(at && r0rc == GN_EFORMAT && strstr(e0.msg, "x7") && r1rc == GN_OK
             && s1.n == 4 && !(s1.has & GN_SNAPSHOT_HAS_SPECIES),
         "omit_species: a type 'x7' refused without it (%s), skipped with "
         "it (%s)",
         e0.msg, r1rc == GN_OK ? "read" : e1.msg);
  gn_io_reader_close(&r0);
  gn_io_reader_close(&r1);
  gn_snapshot_free(&s0);
  gn_snapshot_free(&s1);
}

static int
same_snapshot(const gn_snapshot *a, const gn_snapshot *b)
{
  if (a->step != b->step || a->n != b->n || a->m != b->m || a->has != b->has)
    return 0;
  if (memcmp(&a->box, &b->box, sizeof a->box))
    return 0;
  int ok = !memcmp(a->id, b->id, a->n * sizeof *a->id)
           && !memcmp(a->x, b->x, 3 * a->n * sizeof *a->x)
           && !memcmp(a->r, b->r, a->n * sizeof *a->r)
           && !memcmp(a->i, b->i, a->m * sizeof *a->i)
           && !memcmp(a->j, b->j, a->m * sizeof *a->j)
           && !memcmp(a->f, b->f, 3 * a->m * sizeof *a->f)
           && !memcmp(a->branch, b->branch, 3 * a->m * sizeof *a->branch);
  return ok;
}

static void
hand_made(void)
{
  tu_put(tmp("a.dump"), hand_atoms);
  tu_put(tmp("p.dump"), hand_pairs);
  gn_io_reader *r;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = tu_open_lammps(&r, tmp("a.dump"), tmp("p.dump"), NULL, hand_map, &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(r, &s, &e);
  if (!tap_ok(rc == GN_OK, "hand: first snapshot (%s)", e.msg))
    return;
  tap_ok(s.step == 100 && (s.has & GN_SNAPSHOT_HAS_TIME) && s.time == 0.25
             && s.n == 4 && s.box.periodic[0] && s.box.periodic[1]
             && !s.box.periodic[2] && s.box.hi[2] == 10,
         "hand 1: UNITS and TIME before TIMESTEP (as LAMMPS writes them): step "
         "100, time 0.25, 4 atoms, box pp pp ff");
  tap_ok(s.id[3] == 7 && s.r[2] == 0.5 && s.x[3 * 3 + 2] == 7
             && (s.has & GN_SNAPSHOT_HAS_V) && s.v[0] == 1 && s.v[1] == 2
             && s.v[2] == 3 && (s.has & GN_SNAPSHOT_HAS_MASS)
             && s.mass[2] == 1.5 && (s.has & GN_SNAPSHOT_HAS_IMAGE)
             && s.image[3] == -1 && s.image[3 * 3 + 2] == 1
             && (s.has & GN_SNAPSHOT_HAS_SPECIES) && s.species[3] == 2,
         "hand 1: ids, radii, positions, v, mass, image flags, type");
  /* 2 contacts: the neighbour pair (1,7) at distance 2 > 1.1 is dropped */
  tap_ok(s.m == 2, "hand 1: 2 contacts (the non-touching pair dropped), %zu",
         s.m);
  if (s.m == 2) {
    tap_ok(s.i[0] == 0 && s.j[0] == 1 && s.f[0] == 3.5 && s.f[1] == 0.25
               && s.f[2] == -0.125,
           "hand 1: contact (1,2) force on 1 by 2");
    tap_ok(s.branch[0] == 1.0 && s.branch[1] == 0 && s.branch[2] == 0,
           "hand 1: branch 2 -> 1 across the periodic x boundary = (1,0,0)");
    tap_ok(s.i[1] == 2 && s.j[1] == 0 && s.branch[3] == 0 && s.branch[4] == 1.0
               && s.branch[5] == 0,
           "hand 1: contact (3,1), branch (0,1,0)");
    tap_ok((s.has & GN_SNAPSHOT_HAS_DELTA) && fabs(s.delta[0] - 0.2) < 1e-15
               && fabs(s.delta[1] - 0.1) < 1e-15
               && !(s.has & GN_SNAPSHOT_HAS_FT),
           "hand 1: overlaps r1 + r2 - dist = 0.2, 0.1; no tangential split");
  }
  rc = gn_io_reader_next(r, &s, &e);
  /* x = lo + xs Lx + ys xy + zs xz, y = ys Ly: atom 1 (0.52, 0.2, 5),
   * atom 2 (1.46, 9.6, 5); x2 - x1 = (0.94, 9.4, 0) is one image along y
   * away, which shifts x by xy = 1: branch 1 -> 2 = (-0.06, -0.6, 0) */
  tap_ok(rc == GN_OK && s.step == 200 && s.box.xy == 1 && s.box.lo[0] == 0
             && s.box.hi[0] == 10 && s.n == 2 && fabs(s.x[0] - 0.52) < 1e-15
             && fabs(s.x[1] - 0.2) < 1e-15 && fabs(s.x[3] - 1.46) < 1e-15
             && fabs(s.x[4] - 9.6) < 1e-15 && s.r[0] == 0.6
             && !(s.has & GN_SNAPSHOT_HAS_V),
         "hand 2: tilted box (xy 1) from its bounding box, scaled xs -> x, "
         "diameter -> radius");
  tap_ok(rc == GN_OK && s.m == 1 && s.i[0] == 1 && s.j[0] == 0
             && fabs(s.branch[0] + 0.06) < 1e-14
             && fabs(s.branch[1] + 0.6) < 1e-14 && s.branch[2] == 0,
         "hand 2: branch 1 -> 2 across the tilted y boundary = (-0.06,-0.6,0)");
  rc = gn_io_reader_next(r, &s, &e);
  tap_ok(rc == GN_OK && s.step == 300 && s.m == 0 && s.x[0] == 0.5
             && s.x[3] == 9.5 && (s.has & GN_SNAPSHOT_HAS_IMAGE)
             && s.image[0] == 2 && s.image[3] == -1,
         "hand 3: unwrapped xu wrapped into the box with image flags 2, -1; "
         "zero contacts");
  rc = gn_io_reader_next(r, &s, &e);
  tap_ok(rc == GN_EOF, "hand: end of input");
  gn_io_reader_close(&r);

  /* the same through gzip and through per-processor pieces */
  put_gz(tmp("a.dump.gz"), hand_atoms);
  put_gz(tmp("p.dump.gz"), hand_pairs);
  /* atoms of step 100 split 3 + 1 over two pieces, other steps 2 + 0 */
  tu_put(
      tmp("a.0.dump"),
      "ITEM: UNITS\nlj\nITEM: TIME\n0.25\nITEM: TIMESTEP\n100\nITEM: NUMBER OF "
      "ATOMS\n3\n"
      "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id type x y z radius vx vy vz mass ix iy iz\n"
      "1 1 0.5 5 5 0.6 1 2 3 2.5 0 0 0\n"
      "2 1 9.5 5 5 0.6 0 0 0 2.5 -1 0 0\n"
      "3 2 0.5 6 5 0.5 0 0 0 1.5 0 0 0\n"
      "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n2\n"
      "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 11 1\n0 10 0\n0 10 0\n"
      "ITEM: ATOMS id xs ys zs diameter\n1 0.05 0.02 0.5 1.2\n"
      "2 0.05 0.96 0.5 1.2\n"
      "ITEM: TIMESTEP\n300\nITEM: NUMBER OF ATOMS\n1\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id xu yu zu radius\n1 20.5 5 5 0.6\n");
  tu_put(
      tmp("a.1.dump"),
      "ITEM: UNITS\nlj\nITEM: TIME\n0.25\nITEM: TIMESTEP\n100\nITEM: NUMBER OF "
      "ATOMS\n1\n"
      "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id type x y z radius vx vy vz mass ix iy iz\n"
      "7 2 0.5 5 7 0.5 0 0 0 1.5 0 0 1\n"
      "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n0\n"
      "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 11 1\n0 10 0\n0 10 0\n"
      "ITEM: ATOMS id xs ys zs diameter\n"
      "ITEM: TIMESTEP\n300\nITEM: NUMBER OF ATOMS\n1\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id xu yu zu radius\n2 -0.5 5 5 0.6\n");
  const char *variants[2][2] = { { tmp("a.dump.gz"), tmp("p.dump.gz") },
                                 { tmp("a.%.dump"), tmp("p.dump") } };
  const char *vname[2] = { "gzip'ed files", "per-processor pieces a.%.dump" };
  for (int v = 0; v < 2; v++) {
    gn_io_reader *r1, *r2;
    gn_snapshot s1, s2;
    gn_snapshot_init(&s1);
    gn_snapshot_init(&s2);
    int ok
        = tu_open_lammps(&r1, tmp("a.dump"), tmp("p.dump"), NULL, hand_map, &e)
              == GN_OK
          && tu_open_lammps(&r2, variants[v][0], variants[v][1], NULL, hand_map,
                            &e)
                 == GN_OK;
    int nsnap = 0;
    while (ok) {
      int a = gn_io_reader_next(r1, &s1, &e),
          b = gn_io_reader_next(r2, &s2, &e);
      if (a != b) {
        ok = 0;
        tap_diag("%s: %s", vname[v], e.msg);
      }
      if (a != GN_OK)
        break;
      ok &= same_snapshot(&s1, &s2);
      nsnap++;
    }
    tap_ok(ok && nsnap == 3, "hand: %s give the same 3 snapshots", vname[v]);
    gn_io_reader_close(&r1);
    gn_io_reader_close(&r2);
    gn_snapshot_free(&s1);
    gn_snapshot_free(&s2);
  }

  /* LIGGGHTS compute pair/gran/local (no keywords: pos vel id force ...):
   * columns 13 14 the ids, 15 the periodic flag, 16..18 the force on id1 */
  tu_put(tmp("lig.dump"),
         "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n1\n"
         "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
         "ITEM: ENTRIES c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] c_cpgl[5] "
         "c_cpgl[6] c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] "
         "c_cpgl[12] c_cpgl[13] c_cpgl[14] c_cpgl[15] c_cpgl[16] c_cpgl[17] "
         "c_cpgl[18] c_cpgl[19] c_cpgl[20] c_cpgl[21] c_cpgl[22] c_cpgl[23] "
         "c_cpgl[24] c_cpgl[25]\n"
         "0.5 5 5 9.5 5 5 0 0 0 0 0 0 1 2 1 3.5 0.25 -0.125 0 0 0 0 0 0 "
         "0.01\n"
         "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ENTRIES\n0\n"
         "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
         "ITEM: ENTRIES c_cpgl[1]\n"
         "ITEM: TIMESTEP\n300\nITEM: NUMBER OF ENTRIES\n0\n"
         "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
         "ITEM: ENTRIES c_cpgl[1]\n");
  {
    gn_io_reader_opts o;
    gn_io_reader_opts_init(&o);
    o.format = GN_IO_FORMAT_LIGGGHTS;
    o.path = tmp("a.dump");
    o.path2 = tmp("lig.dump");
    gn_errctx_clear(&e);
    rc = gn_io_reader_open(&r, &o, &e);
    if (rc == GN_OK)
      rc = gn_io_reader_next(r, &s, &e);
    tap_ok(rc == GN_OK && s.m == 1 && s.i[0] == 0 && s.j[0] == 1
               && s.f[0] == 3.5 && s.f[2] == -0.125 && s.branch[0] == 1.0,
           "liggghts: default pair/gran/local columns (%s)", e.msg);
    if (rc == GN_OK) {
      /* the second snapshot has a 1-column header: no id columns */
      rc = gn_io_reader_next(r, &s, &e);
      tap_ok(rc == GN_EFORMAT && strstr(e.msg, "no such column"),
             "liggghts: a header without the preset's columns is an error "
             "(%s)",
             e.msg);
      gn_io_reader_close(&r);
    }
    /* keywords given: id force_normal force_tangential delta */
    tu_put(tmp("lig2.dump"),
           "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n1\n"
           "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
           "ITEM: ENTRIES c_g[1] c_g[2] c_g[3] c_g[4] c_g[5] c_g[6] c_g[7] "
           "c_g[8] c_g[9] c_g[10]\n"
           "2 1 1 -3 0 0 0 0.5 0.25 0.2\n");
    o.path2 = tmp("lig2.dump");
    o.preset = "liggghts:id,force_normal,force_tangential,delta";
    tu_put(tmp("a1.dump"),
           "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n"
           "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
           "ITEM: ATOMS id x y z radius\n1 0.5 5 5 0.6\n2 9.5 5 5 0.6\n");
    o.path = tmp("a1.dump");
    rc = gn_io_reader_open(&r, &o, &e);
    if (rc == GN_OK)
      rc = gn_io_reader_next(r, &s, &e);
    tap_ok(rc == GN_OK && s.m == 1 && s.i[0] == 1 && s.f[0] == -3
               && s.f[1] == 0.5 && s.f[2] == 0.25
               && (s.has & GN_SNAPSHOT_HAS_FT) && s.ft[0] == 0 && s.ft[1] == 0.5
               && s.delta[0] == 0.2 && s.branch[0] == -1.0,
           "liggghts:id,force_normal,force_tangential,delta: f = fn + ft, "
           "delta, branch 1 -> 2 = (-1,0,0) (%s)",
           e.msg);
    if (rc == GN_OK || r)
      gn_io_reader_close(&r);
    /* history=N is a number: atoi took "abc" and "3x" as 0 and 3 */
    static const char *const bad[] = { "abc", "3x", "", "-1", "1e1" };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
      char preset[96];
      snprintf(preset, sizeof preset, "liggghts:id,history=%s,delta", bad[k]);
      o.preset = preset;
      gn_errctx_clear(&e);
      rc = gn_io_reader_open(&r, &o, &e);
      if (rc == GN_OK) {
        rc = gn_io_reader_next(r, &s, &e);
        gn_io_reader_close(&r);
      }
      char want[32];
      snprintf(want, sizeof want, "history=%s:", bad[k]);
      tap_ok(rc == GN_EINVAL && strstr(e.msg, want),
             "liggghts: history=%s is an option error (%s)", bad[k], e.msg);
    }
    o.preset = "liggghts:id,force_normal,force_tangential,delta,history=0";
    gn_errctx_clear(&e);
    rc = gn_io_reader_open(&r, &o, &e);
    if (rc == GN_OK)
      rc = gn_io_reader_next(r, &s, &e);
    tap_ok(rc == GN_OK && s.m == 1 && s.delta[0] == 0.2,
           "liggghts: history=0 (a number) is accepted (%s)", e.msg);
    if (rc == GN_OK || r)
      gn_io_reader_close(&r);
  }
  gn_snapshot_free(&s);
}

/* ---------------------------------------------------------------- bad */

typedef struct {
  const char *name, *atoms, *pairs;
  const char *file; /* "a" or "p": the file the error must name */
  long line;
  const char *msg; /* a substring of the message */
} bad_case;

#define A_HEAD(n)                                                              \
  "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n" #n "\n"                       \
  "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\nITEM: ATOMS id x y z radius\n"
#define P_HEAD(step, n)                                                        \
  "ITEM: TIMESTEP\n" #step "\nITEM: NUMBER OF ENTRIES\n" #n "\n"               \
  "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"                              \
  "ITEM: ENTRIES c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n"
#define TWO_ATOMS A_HEAD(2) "1 1 1 1 0.6\n2 2 1 1 0.6\n"

static void
bad_inputs(void)
{
  static const bad_case cases[] = {
    { "too few fields in an atom row", A_HEAD(2) "1 1 1 1 0.6\n2 2 1 1\n",
      P_HEAD(100, 0), "a", 11, "4 fields, the header names 5 columns" },
    { "too many fields in a contact row", TWO_ATOMS,
      P_HEAD(100, 1) "1 2 1.0 1 0 0 7\n", "p", 10,
      "7 fields, the header names 6 columns" },
    { "non-numeric field", TWO_ATOMS, P_HEAD(100, 1) "1 2 1.0 1 x0 0\n", "p",
      10, "column c_f[2]: non-numeric field 'x0'" },
    { "NaN force", TWO_ATOMS, P_HEAD(100, 1) "1 2 1.0 nan 0 0\n", "p", 10,
      "column c_f[1]: non-finite field 'nan'" },
    { "Inf position", A_HEAD(2) "1 1 1 1 0.6\n2 -inf 1 1 0.6\n", P_HEAD(100, 0),
      "a", 11, "column x: non-finite field '-inf'" },
    { "contact naming an unknown id", TWO_ATOMS,
      P_HEAD(100, 1) "1 9 1.0 1 0 0\n", "p", 10,
      "contact names atom 9, which is not in the atom dump" },
    { "truncated last snapshot (atoms)", TWO_ATOMS A_HEAD(2) "1 1 1 1 0.6\n",
      P_HEAD(100, 0) P_HEAD(100, 0), "a", 21,
      "truncated snapshot: step 100 announces 2 rows, the file ends after 1" },
    { "truncated header", TWO_ATOMS "ITEM: TIMESTEP\n200\nITEM: NUMBER OF",
      P_HEAD(100, 0) P_HEAD(200, 0), "a", 14, "the last line has no end" },
    { "file cut inside the last number", TWO_ATOMS,
      P_HEAD(100, 1) "1 2 1.0 1 0 0.2", "p", 10, "the last line has no end" },
    { "an ITEM: line where a row should be", TWO_ATOMS,
      P_HEAD(100, 2) "1 2 1.0 1 0 0\n" P_HEAD(200, 0), "p", 11,
      "announces 2 rows, the next ITEM: comes after 1" },
    { "mismatched timesteps", TWO_ATOMS, P_HEAD(200, 0), "p", 1,
      "timestep 200, but the atom dump" },
    { "contact file ends first", TWO_ATOMS TWO_ATOMS, P_HEAD(100, 0), "a", 12,
      "atoms at step 100, but the contact dump" },
    /* issue 9: the line of the second listing (was the TIMESTEP line) */
    { "atom id twice", A_HEAD(2) "1 1 1 1 0.6\n1 2 1 1 0.6\n", P_HEAD(100, 0),
      "a", 11, "atom id 1 appears twice (first at" },
    { "negative radius", A_HEAD(1) "1 1 1 1 -0.6\n", P_HEAD(100, 0), "a", 10,
      "radius -0.59999999999999998 is not positive" },
    { "no radius column",
      "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n0\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\nITEM: ATOMS id x y z\n",
      P_HEAD(100, 0), "a", 1, "no column radius" },
    { "not a dump", "hello\n", P_HEAD(100, 0), "a", 1,
      "expected ITEM: TIMESTEP, found 'hello'" },
    { "non-integer id", TWO_ATOMS, P_HEAD(100, 1) "1.5 2 1.0 1 0 0\n", "p", 10,
      "id1 1.5 is not an integer atom id" },
    /* values a cast to long or int would turn into undefined behaviour or
     * a silently different id */
    { "atom id 2^53 + 1 (a double rounds it to 2^53)",
      A_HEAD(1) "9007199254740993 1 1 1 0.6\n", P_HEAD(100, 0), "a", 10,
      "atom id 9007199254740993 is not below 2^53" }, /* issue 9: as written */
    { "contact id 1e300", TWO_ATOMS, P_HEAD(100, 1) "1 1e300 1.0 1 0 0\n", "p",
      10, "id2 1e300 is not below 2^53" },
    { "image flag 1e300",
      "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n1\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id x y z radius ix iy iz\n1 1 1 1 0.6 0 1e300 0\n",
      P_HEAD(100, 0), "a", 10,
      "atom 1: image flag 1.0000000000000001e+300 is not" },
    { "type 4e9",
      "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n1\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id type x y z radius\n1 4e9 1 1 1 0.6\n",
      P_HEAD(100, 0), "a", 10, "atom 1: type 4000000000 is not an integer" },
    { "unwrapped position 1e300 boxes away",
      "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n1\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id xu yu zu radius\n1 1 1e301 1 0.6\n",
      P_HEAD(100, 0), "a", 10, "atom 1: unwrapped position more than 10^9" },
    { "hexadecimal field", TWO_ATOMS, P_HEAD(100, 1) "1 2 1.0 0x1p3 0 0\n", "p",
      10, "column c_f[1]: non-numeric field '0x1p3'" },
  };
  tu_put(tmp("bad-empty-a"), "");
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    const bad_case *c = &cases[k];
    tu_put(tmp("bad-a"), c->atoms);
    tu_put(tmp("bad-p"), c->pairs);
    gn_io_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = tu_open_lammps(&r, tmp("bad-a"), tmp("bad-p"), NULL, hand_map, &e);
    int last = GN_OK;
    while (rc == GN_OK && (last = gn_io_reader_next(r, &s, &e)) == GN_OK)
      ;
    if (rc == GN_OK)
      gn_io_reader_close(&r);
    const char *want = !strcmp(c->file, "a") ? tmp("bad-a") : tmp("bad-p");
    int ok = rc == GN_OK && last == GN_EFORMAT && !strcmp(e.file, want)
             && e.line == c->line && strstr(e.msg, c->msg);
    tap_ok(ok, "bad input, %s: %s:%ld: %s", c->name,
           strrchr(e.file, '/') ? strrchr(e.file, '/') + 1 : e.file, e.line,
           e.msg);
    if (!ok)
      tap_diag("expected %s:%ld: ...%s...", c->file, c->line, c->msg);
    gn_snapshot_free(&s);
  }
  /* per-processor pieces at different timesteps; a corrupt gzip file */
  {
    tu_put(tmp("pc.0"), TWO_ATOMS);
    tu_put(tmp("pc.1"), "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n0\n"
                        "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
                        "ITEM: ATOMS id x y z radius\n");
    tu_put(tmp("pc-p"), P_HEAD(100, 0));
    gn_io_reader *r;
    gn_errctx e;
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = tu_open_lammps(&r, tmp("pc.%"), tmp("pc-p"), NULL, hand_map, &e);
    if (rc == GN_OK) {
      rc = gn_io_reader_next(r, &s, &e);
      gn_io_reader_close(&r);
    }
    tap_ok(
        rc == GN_EFORMAT && !strcmp(e.file, tmp("pc.1")) && e.line == 1
            && strstr(e.msg, "piece at step 200, the first piece at step 100"),
        "bad input, per-processor pieces at different steps: %s:%ld: %s",
        strrchr(e.file, '/') + 1, e.line, e.msg);
    put_gz(tmp("z.gz"), hand_atoms);
    /* cut the compressed stream in the middle */
    FILE *f = fopen(tmp("z.gz"), "rb");
    char buf[4096];
    size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
    if (f)
      fclose(f);
    f = fopen(tmp("z.gz"), "wb");
    if (f) {
      fwrite(buf, 1, n / 2, f);
      fclose(f);
    }
    rc = tu_open_lammps(&r, tmp("z.gz"), tmp("p.dump"), NULL, hand_map, &e);
    int last = rc;
    while (rc == GN_OK && (last = gn_io_reader_next(r, &s, &e)) == GN_OK)
      ;
    if (rc == GN_OK)
      gn_io_reader_close(&r);
    tap_ok(rc == GN_OK && last != GN_OK && last != GN_EOF
               && !strcmp(e.file, tmp("z.gz"))
               && strstr(e.msg, "read error: unexpected end of file"),
           "bad input, a gzip file cut short: %s:%ld: %s",
           strrchr(e.file, '/') ? strrchr(e.file, '/') + 1 : e.file, e.line,
           e.msg);
    gn_snapshot_free(&s);
  }
  /* LAMMPS's per-processor dump local: header in piece 0 only (with piece
   * 0's count), rows of piece 1 continue the index numbering.  Step 100:
   * piece 0 rows 1, 2, piece 1 none; step 200: piece 0 row 1, piece 1
   * rows 2, 3 */
  {
    tu_put(tmp("hl-a"),
           A_HEAD(3) "1 1 1 1 0.6\n2 2 1 1 0.6\n3 1 2 1 0.6\n"
                     "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n3\n"
                     "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
                     "ITEM: ATOMS id x y z radius\n1 1 1 1 0.6\n2 2 1 1 0.6\n"
                     "3 1 2 1 0.6\n");
#define HL_HEAD(step, n)                                                       \
  "ITEM: TIMESTEP\n" #step "\nITEM: NUMBER OF ENTRIES\n" #n "\n"               \
  "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"                              \
  "ITEM: ENTRIES index c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n"
    tu_put(tmp("hl-p.0"),
           HL_HEAD(100, 2) "1 1 2 1 1 0 0\n2 1 3 1 0 1 0\n" HL_HEAD(
               200, 1) "1 1 2 1 2 0 0\n");
    tu_put(tmp("hl-p.1"), "2 2 3 1.1 0 0 5\n3 1 3 1 0 7 0\n");
    gn_io_reader *r;
    gn_errctx e;
    gn_snapshot s;
    gn_snapshot_init(&s);
    gn_errctx_clear(&e);
    int rc = tu_open_lammps(&r, tmp("hl-a"), tmp("hl-p.%"), NULL, hand_map, &e);
    int r1 = rc, r2 = rc, r3 = rc;
    size_t m1 = 0, m2 = 0;
    double f2 = 0, f3 = 0;
    if (rc == GN_OK) {
      r1 = gn_io_reader_next(r, &s, &e);
      m1 = s.m;
      r2 = gn_io_reader_next(r, &s, &e);
      m2 = s.m;
      if (m2 == 3) {
        f2 = s.f[3 * 1 + 2];
        f3 = s.f[3 * 2 + 1];
      }
      r3 = gn_io_reader_next(r, &s, &e);
      gn_io_reader_close(&r);
    }
    tap_ok(r1 == GN_OK && m1 == 2 && r2 == GN_OK && m2 == 3 && f2 == 5
               && f3 == 7 && r3 == GN_EOF,
           "headerless per-processor dump local pieces: 2, then 1 + 2 "
           "contacts, assigned by the index column (%s)",
           e.msg);
    tu_put(tmp("hl-q.0"), P_HEAD(100, 1) "1 2 1.0 1 0 0\n");
    tu_put(tmp("hl-q.1"), "1 2 1.0 1 0 0\n");
    tu_put(tmp("hl-b"), TWO_ATOMS);
    rc = tu_open_lammps(&r, tmp("hl-b"), tmp("hl-q.%"), NULL, hand_map, &e);
    if (rc == GN_OK) {
      rc = gn_io_reader_next(r, &s, &e);
      gn_io_reader_close(&r);
    }
    tap_ok(rc == GN_EFORMAT && strstr(e.msg, "does not have")
               && !strcmp(e.file, tmp("hl-q.1")),
           "bad input, headerless piece without an index column: %s", e.msg);
    gn_snapshot_free(&s);
  }
  /* LIGGGHTS 3.8.0's own dump (tests/data/liggghts, made by the
   * liggghts-peer test's author): pair/gran/local with every keyword but
   * heatFlux, last snapshot's columns 13 14 16-24 32-35.  The preset must
   * place delta (32) before the contact point (33-35): then every delta is
   * r1 + r2 - |l| of the atom dump and every contact point lies between
   * the centres */
  {
    char la[600], lp[600];
    snprintf(la, sizeof la, "%s/../liggghts/atoms.dump.gz", data);
    snprintf(lp, sizeof lp, "%s/../liggghts/pairs-split.dump.gz", data);
    gn_io_reader_opts o;
    gn_io_reader_opts_init(&o);
    o.format = GN_IO_FORMAT_LIGGGHTS;
    o.path = la;
    o.path2 = lp;
    o.preset = "liggghts:pos,vel,id,force,force_normal,force_tangential,"
               "torque,history=3,contactArea,delta,contactPoint";
    gn_io_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_snapshot s;
    gn_snapshot_init(&s);
    FILE *probe = fopen(lp, "rb");
    if (!probe) {
      tap_skip("tests/data/liggghts not in this tree");
    } else {
      fclose(probe);
      /* the atom dump has three snapshots, pairs-split only the last:
       * read the atoms' last snapshot by pairing with a reader that skips */
      int rc = gn_io_reader_open(&r, &o, &e);
      double worst_d = -1, worst_c = -1;
      size_t m = 0;
      if (rc == GN_OK) {
        rc = gn_io_reader_next(r, &s, &e);
        gn_io_reader_close(&r);
      }
      if (rc == GN_EFORMAT && strstr(e.msg, "timestep")) {
        /* expected: the atom dump starts at an earlier step; use only its
         * last snapshot, cut out into a temporary file */
        char cmd[1600];
        snprintf(cmd, sizeof cmd,
                 "gzip -dc '%s' | awk '/^ITEM: TIMESTEP/ {n++} n == 3' > '%s'",
                 la, tmp("lig-last.dump"));
        o.path = system(cmd) == 0 ? tmp("lig-last.dump") : la;
        gn_errctx_clear(&e);
        rc = gn_io_reader_open(&r, &o, &e);
        if (rc == GN_OK) {
          rc = gn_io_reader_next(r, &s, &e);
          gn_io_reader_close(&r);
        }
      }
      if (rc == GN_OK) {
        m = s.m;
        worst_d = worst_c = 0;
        for (size_t c = 0; c < s.m; c++) {
          const double *l = s.branch + 3 * c, *cp = s.cpoint + 3 * c;
          double ll = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
          double want = s.r[s.i[c]] + s.r[s.j[c]] - ll;
          worst_d = fmax(worst_d, fabs(s.delta[c] - want) / s.r[s.i[c]]);
          /* c - x2 (minimum image) and x1 - c add up to l */
          double a[3], b[3];
          gn_box_min_image(&s.box, cp, s.x + 3 * s.j[c], a);
          gn_box_min_image(&s.box, s.x + 3 * s.i[c], cp, b);
          double la2 = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
          double lb2 = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
          worst_c = fmax(worst_c, fabs(la2 + lb2 - ll) / ll);
        }
      }
      tap_ok(rc == GN_OK && m > 100 && worst_d < 1e-9 && worst_c < 1e-9
                 && (s.has & GN_SNAPSHOT_HAS_CPOINT)
                 && (s.has & GN_SNAPSHOT_HAS_FT),
             "LIGGGHTS 3.8.0 pair/gran/local, liggghts:...,delta,contactPoint: "
             "%zu contacts, delta = r1 + r2 - |l| (%.2g), contact point "
             "between the centres (%.2g) (%s)",
             m, worst_d, worst_c, e.msg);
    }
    gn_snapshot_free(&s);
  }
  /* unwrapped coordinates in a tilted box (xy = 1): (11.7, 15, 5) is one
   * image up in y, which shifts x by xy: (10.7, 5, 5); at y = 5 the cell
   * spans x in [0.5, 10.5), so one image in x: (0.7, 5, 5), images (1,1,0) */
  {
    tu_put(tmp("tu-a"), "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n1\n"
                        "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 11 1\n0 10 0\n"
                        "0 10 0\nITEM: ATOMS id xu yu zu radius\n"
                        "1 11.7 15 5 0.5\n");
    tu_put(tmp("tu-p"), P_HEAD(100, 0));
    gn_io_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = tu_open_lammps(&r, tmp("tu-a"), tmp("tu-p"), NULL, hand_map, &e);
    if (rc == GN_OK) {
      rc = gn_io_reader_next(r, &s, &e);
      gn_io_reader_close(&r);
    }
    tap_ok(rc == GN_OK && s.n == 1 && fabs(s.x[0] - 0.7) < 1e-14 && s.x[1] == 5
               && s.x[2] == 5 && s.image[0] == 1 && s.image[1] == 1
               && s.image[2] == 0,
           "unwrapped xu yu in a tilted box: (11.7,15,5) -> (0.7,5,5), "
           "images (1,1,0) (%s)",
           e.msg);
    gn_snapshot_free(&s);
  }
  /* an empty snapshot (no atoms, no contacts) is refused, as by every
   * reader (issue 9: convert and state take and refuse the same inputs) */
  tu_put(tmp("e-a"), A_HEAD(0));
  tu_put(tmp("e-p"), P_HEAD(100, 0));
  gn_io_reader *r;
  gn_errctx e;
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = tu_open_lammps(&r, tmp("e-a"), tmp("e-p"), NULL, hand_map, &e);
  if (rc == GN_OK) {
    rc = gn_io_reader_next(r, &s, &e);
    int rc2 = gn_io_reader_next(r, &s, &e);
    tap_ok(rc == GN_EFORMAT && strstr(e.msg, "empty snapshot: no particles")
               && e.line == 5 && rc2 == GN_EFORMAT,
           "an empty snapshot is refused at its box line (%s)", e.msg);
    gn_io_reader_close(&r);
  } else {
    tap_ok(0, "empty snapshot: %s", e.msg);
  }
  /* map errors are reported at open or at the first header */
  rc = tu_open_lammps(&r, tmp("e-a"), tmp("e-p"), NULL, "id1=c_c[1],foo=c_d",
                      &e);
  tap_ok(rc == GN_EINVAL && strstr(e.msg, "unknown key 'foo'"),
         "--map with an unknown key: %s", e.msg);
  rc = tu_open_lammps(&r, tmp("e-a"), tmp("e-p"), "nosuch", NULL, &e);
  tap_ok(rc == GN_EINVAL && strstr(e.msg, "unknown preset"),
         "unknown preset: %s", e.msg);
  rc = tu_open_lammps(&r, tmp("e-a"), tmp("e-p"), NULL, NULL, &e);
  tap_ok(rc == GN_EINVAL && strstr(e.msg, "--preset"), "no map at all: %s",
         e.msg);
  rc = tu_open_lammps(&r, tmp("e-a"), tmp("e-p"), NULL, "id1=c_c[1],id2=c_c[2]",
                      &e);
  if (rc == GN_OK) {
    rc = gn_io_reader_next(r, &s, &e);
    gn_io_reader_close(&r);
  }
  tap_ok(rc == GN_EINVAL && strstr(e.msg, "must give the force"),
         "a map without a force: %s", e.msg);
  rc = tu_open_lammps(&r, tmp("nofile"), tmp("e-p"), NULL, hand_map, &e);
  tap_ok(rc == GN_EIO && strstr(e.msg, "cannot open"), "missing file: %s",
         e.msg);
  gn_snapshot_free(&s);
}

/* ---------------------------------------------------------------- walls */

/* Two fix wall/gran ... contacts arrays (f_3: a floor at z = 0, f_4: a
 * ceiling at z = 10 and a wall whose point for atom 3 lies across the
 * periodic x face), and a 3-column fix array f_5 that is not one. */
static const char *wall_atoms
    = "ITEM: TIMESTEP\n0\n"
      "ITEM: NUMBER OF ATOMS\n3\n"
      "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id x y z radius f_5[1] f_5[2] f_5[3] f_3[1] f_3[2] f_3[3] "
      "f_3[4] f_3[5] f_3[6] f_3[7] f_3[8] f_4[1] f_4[2] f_4[3] f_4[4] f_4[5] "
      "f_4[6] f_4[7] f_4[8]\n"
      "1 0.3 5 0.45 0.5 7 7 7 1 0.2 0 3 0.3 5 0 0.5 0 0 0 0 0 0 0 0\n"
      "2 9.8 5 9.6 0.5 7 7 7 0 0 0 0 0 0 0 0 1 0 0 -2 9.8 5 10 0.5\n"
      "3 0.2 2 0.4 0.5 7 7 7 1 0 0 1 0.2 2 0 0.5 1 -1.5 0 0 9.9 2 0.4 0.5\n";

static const char *wall_pairs
    = "ITEM: TIMESTEP\n0\n"
      "ITEM: NUMBER OF ENTRIES\n1\n"
      "ITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n"
      "ITEM: ENTRIES c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3] c_t[1] c_t[2] "
      "c_t[3]\n"
      "1 3 0.9 0.5 0 0 0 0.1 0\n";

static void
walls(void)
{
  tu_put(tmp("wa.dump"), wall_atoms);
  tu_put(tmp("wp.dump"), wall_pairs);
  const char *map = "id1=c_c[1],id2=c_c[2],dist=c_d,fnx=c_f[1],fny=c_f[2],"
                    "fnz=c_f[3],ftx=c_t[1],fty=c_t[2],ftz=c_t[3]";
  gn_io_reader *r;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = tu_open_lammps(&r, tmp("wa.dump"), tmp("wp.dump"), NULL, map, &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(r, &s, &e);
  gn_io_reader_close(&r);
  if (!tap_ok(rc == GN_OK && s.m == 5,
              "walls: 1 pair + 4 wall contacts of f_3 and f_4 (f_5 is not "
              "one): %zu (%s)",
              s.m, e.msg))
    return;
  /* expected, by hand: atom, force, branch x - p (minimum image), the
   * tangential part f - (f.n) n, the overlap r - |l| */
  const struct {
    size_t i;
    double f[3], l[3], ft[3], delta;
  } w[4] = { { 0, { 0.2, 0, 3 }, { 0, 0, 0.45 }, { 0.2, 0, 0 }, 0.05 },
             { 1, { 0, 0, -2 }, { 0, 0, -0.4 }, { 0, 0, 0 }, 0.1 },
             { 2, { 0, 0, 1 }, { 0, 0, 0.4 }, { 0, 0, 0 }, 0.1 },
             { 2, { -1.5, 0, 0 }, { 0.3, 0, 0 }, { 0, 0, 0 }, 0.2 } };
  int bad = 0;
  for (int k = 0; k < 4; k++) {
    size_t c = 1 + (size_t)k;
    bad += s.i[c] != w[k].i || s.j[c] != GN_SNAPSHOT_NO_PARTICLE;
    for (int a = 0; a < 3; a++)
      bad += !(fabs(s.f[3 * c + a] - w[k].f[a]) <= 1e-15)
             + !(fabs(s.branch[3 * c + a] - w[k].l[a]) <= 1e-14)
             + !(fabs(s.ft[3 * c + a] - w[k].ft[a]) <= 1e-15);
    bad += !(fabs(s.delta[c] - w[k].delta) <= 1e-14);
  }
  tap_ok(bad == 0 && s.j[0] == 2 && s.i[0] == 0,
         "walls: after the pair, in atom order and f_3 before f_4: force, "
         "branch x - p (atom 3's wall point across the periodic x face: "
         "(0.3, 0, 0)), tangential part, overlap r - |l| (%d wrong)",
         bad);
  rc = tu_open_lammps(&r, tmp("wa.dump"), tmp("wp.dump"), NULL,
                      "id1=c_c[1],id2=c_c[2],fx=c_f[1],fy=c_f[2],fz=c_f[3],"
                      "wall=f_4",
                      &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(r, &s, &e);
  gn_io_reader_close(&r);
  tap_ok(rc == GN_OK && s.m == 3 && s.i[1] == 1 && s.i[2] == 2
             && s.f[3 * 2] == -1.5 && !(s.has & GN_SNAPSHOT_HAS_FT)
             && !(s.has & GN_SNAPSHOT_HAS_DELTA),
         "walls: wall=f_4 reads f_4 alone (2 walls); no ft, delta without "
         "them in the contact map");
  rc = tu_open_lammps(&r, tmp("wa.dump"), tmp("wp.dump"), NULL,
                      "id1=c_c[1],id2=c_c[2],fx=c_f[1],fy=c_f[2],fz=c_f[3],"
                      "wall=f_5",
                      &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(r, &s, &e);
  gn_io_reader_close(&r);
  tap_ok(rc == GN_EFORMAT && strstr(e.msg, "wall=f_5") && e.line == 1
             && strstr(e.file, "wa.dump"),
         "walls: wall=f_5 (3 columns): refused, the file and the snapshot's "
         "line named, as for a missing atom column (%s)",
         e.msg);
  gn_snapshot_free(&s);
}

int
main(void)
{
  tu_scratch(tmpdir, sizeof tmpdir, "test-io-lammps");
  const char *src = getenv("top_srcdir");
  snprintf(data, sizeof data, "%s/tests/data/lammps", src && *src ? src : ".");
  real_run("hooke", "lammps-hooke", 0);
  real_run("granular", "lammps-granular", 0);
  /* the same scene on 2 MPI ranks: per-processor files hookemp-*.%.dump.gz */
  real_run("hookemp", "lammps-hooke", 1);
  triclinic_run();
  omit_branch();
  omit_species();
  hand_made();
  walls();
  bad_inputs();
  if (tu_rmtree(tmpdir))
    tap_diag("could not remove %s", tmpdir);
  return tap_done();
}
