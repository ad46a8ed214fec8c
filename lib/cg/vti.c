/* vti.c -- the coarse-grained fields as VTK image data (see gn_cg.h).
 * Format: VTK's XML "ImageData" file (VTK User's Guide, "VTK File
 * Formats"), cell data: ASCII DataArrays (gn_cg_write_vti) or raw
 * appended binary ones (gn_cg_write_vti_raw). */
#include <config.h>

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "core/outfile_impl.h"
#include "core/util_impl.h"
#include <granum/gn_cg.h>

enum {
  F_RHO,
  F_NU,
  F_NUMBER,
  F_C,
  F_P,
  F_FLAGS,
  F_V,
  F_B,
  F_S,
  F_SK,
  F_SC,
  F_SB,
  F_FAB,
  F_N
};
static const char *const fname[F_N] = { "rho",
                                        "nu",
                                        "number",
                                        "C",
                                        "p",
                                        "flags",
                                        "velocity",
                                        "body_force",
                                        "stress",
                                        "kinetic_stress",
                                        "contact_stress",
                                        "boundary_stress",
                                        "fabric" };
static const int fcomp[F_N] = { 1, 1, 1, 1, 1, 1, 3, 3, 9, 9, 9, 9, 9 };

static const double *
field(const gn_cg_cell *c, int f, double *tmp)
{
  switch (f) {
  case F_RHO:
    return &c->rho;
  case F_NU:
    return &c->nu;
  case F_NUMBER:
    return &c->number;
  case F_C:
    return &c->C;
  case F_P:
    *tmp = (c->s[0] + c->s[4] + c->s[8]) / 3;
    return tmp;
  case F_FLAGS:
    *tmp = (double)c->flags;
    return tmp;
  case F_V:
    return c->v;
  case F_B:
    return c->b;
  case F_S:
    return c->s;
  case F_SK:
    return c->sk;
  case F_SC:
    return c->sc;
  case F_SB:
    return c->sb;
  default:
    return c->fabric;
  }
}

/* The grid's refusals before anything is opened (both encodings). */
static int
vti_grid_check(const gn_cg_grid *g, const char *path, gn_errctx *e)
{
  if (g->nsnap == 0)
    return gn_error_set(e, GN_EDOM, path, 0, "no snapshot added to the grid");
  if (g->tilted)
    return gn_error_set(e, GN_ENOTSUP, path, 0,
                        "the grid is in a triclinic box's lattice "
                        "coordinates: VTK image data holds only an "
                        "orthogonal grid, no file written (use the table)");
  if ((g->o.want & GN_CG_WANT_ALL) != GN_CG_WANT_ALL)
    return gn_error_set(e, GN_ENOTSUP, path, 0,
                        "the grid has not every field (want 0x%x): the "
                        "image data holds them all, no file written",
                        g->o.want);
  return GN_OK;
}

/* Whether v[0..n) holds an infinity (*inf) or a nan (*nan): or-ed in,
 * without a branch a value (two at a time by SSE2). */
static inline void
scan_values(const double *v, size_t n, int *inf, int *nan)
{
  size_t q = 0;
#ifdef __SSE2__
  const __m128d mag = _mm_castsi128_pd(_mm_set1_epi64x(INT64_MAX)),
                pinf = _mm_set1_pd(INFINITY);
  __m128d i2 = _mm_setzero_pd(), n2 = _mm_setzero_pd();
  for (; q + 2 <= n; q += 2) {
    __m128d x = _mm_loadu_pd(v + q);
    i2 = _mm_or_pd(i2, _mm_cmpeq_pd(_mm_and_pd(x, mag), pinf));
    n2 = _mm_or_pd(n2, _mm_cmpunord_pd(x, x));
  }
  *inf |= _mm_movemask_pd(i2) != 0;
  *nan |= _mm_movemask_pd(n2) != 0;
#endif
  for (; q < n; q++) {
    *inf |= fabs(v[q]) == INFINITY;
    *nan |= v[q] != v[q];
  }
}

/* issue 9: every value written is finite or a documented nan: a field of
 * a cell without mass (its flags say so), C of a cell without particles
 * (number 0), the contact fields of a grid whose contacts were not read;
 * an infinite value (an overflow) or any other nan is refused, never
 * written.  GN_OK, or GN_ERANGE naming cell k and the array. */
static int
vti_cell_check(const gn_cg_grid *g, size_t k, const gn_cg_cell *c,
               const char *path, gn_errctx *e)
{
  int massless = (c->flags & (GN_CG_FLAG_NO_MASS | GN_CG_FLAG_EMPTY)) != 0;
  int unread = (c->flags & GN_CG_FLAG_CONTACTS_UNREAD) != 0;
  /* first every value written (field()'s; flags an integer) in the
   * cell's runs of them: no infinity, and no nan or a cell without mass
   * (where every nan is documented), is nothing to refuse; else value by
   * value below */
  _Static_assert(offsetof(gn_cg_cell, nu)
                         == offsetof(gn_cg_cell, number) + 2 * sizeof(double)
                     && offsetof(gn_cg_cell, C)
                            == offsetof(gn_cg_cell, v) + 3 * sizeof(double)
                     && offsetof(gn_cg_cell, fabric)
                            == offsetof(gn_cg_cell, sk) + 36 * sizeof(double),
                 "gn_cg_cell's runs of written values");
  /* the scans below cover every field but F_FLAGS (an integer): 56 of
   * fcomp's 57 values; a field added must join them */
  _Static_assert(F_N == 13, "vti_cell_check's scans name every field");
  double p = (c->s[0] + c->s[4] + c->s[8]) / 3; /* field(F_P) */
  int inf = 0, nan = 0;
  scan_values(&c->number, 3, &inf, &nan); /* number rho nu */
  scan_values(c->v, 4, &inf, &nan);       /* v C */
  scan_values(c->sk, 45, &inf, &nan);     /* sk sc sb s fabric */
  scan_values(c->b, 3, &inf, &nan);
  scan_values(&p, 1, &inf, &nan);
  if (!inf && (!nan || massless))
    return GN_OK;
  for (int f = 0; f < F_N; f++) {
    double tmp;
    const double *v = field(c, f, &tmp);
    int cfield = f == F_C || f == F_P || f == F_S || f == F_SC || f == F_SB
                 || f == F_FAB;
    for (int q = 0; q < fcomp[f]; q++)
      if (!isfinite(v[q])
          && !(isnan(v[q])
               && (massless || (f == F_C && !(c->number > 0))
                   || (unread && cfield))))
        return gn_error_set(
            e, GN_ERANGE, path, 0,
            "cell %zu (%zu,%zu,%zu), %s: %s (%s); no file "
            "written",
            k, k % g->n[0], k / g->n[0] % g->n[1], k / g->n[0] / g->n[1],
            fname[f], isnan(v[q]) ? "nan" : "inf",
            isnan(v[q]) ? "not finite where mass and particles are"
                        : "overflows the range of a double");
  }
  return GN_OK;
}

/* The provenance lines (notes: lines ended by '\n', the last one's
 * optional; NULL or empty: none) as the image's FieldData: one String
 * array "provenance", a tuple a line, written as VTK writes a string
 * array in ASCII (each byte's code, a 0 after each string). */
static void
field_data(FILE *fp, const char *notes)
{
  if (!notes)
    return;
  size_t nl = 0;
  for (const char *q = notes; *q; nl++) {
    const char *eol = strchr(q, '\n');
    q = eol ? eol + 1 : q + strlen(q);
  }
  if (nl == 0)
    return;
  fprintf(fp,
          "    <FieldData>\n"
          "      <DataArray type=\"String\" Name=\"provenance\" "
          "NumberOfTuples=\"%zu\" format=\"ascii\">\n",
          nl);
  for (const char *q = notes; *q;) {
    fputs("       ", fp);
    for (; *q && *q != '\n'; q++)
      fprintf(fp, " %u", (unsigned)(unsigned char)*q);
    fputs(" 0\n", fp);
    if (*q)
      q++;
  }
  fputs("      </DataArray>\n    </FieldData>\n", fp);
}

/* The grid's ImageData, FieldData (the provenance), Piece and CellData
 * start tags (both encodings). */
static void
image_head(FILE *fp, const gn_cg_grid *g, const char *notes)
{
  fprintf(fp,
          "  <ImageData WholeExtent=\"0 %zu 0 %zu 0 %zu\" "
          "Origin=\"%.17g %.17g %.17g\" Spacing=\"%.17g %.17g %.17g\">\n",
          g->n[0], g->n[1], g->n[2], g->lo[0], g->lo[1], g->lo[2], g->h[0],
          g->h[1], g->h[2]);
  field_data(fp, notes);
  fprintf(fp, "    <Piece Extent=\"0 %zu 0 %zu 0 %zu\">\n", g->n[0], g->n[1],
          g->n[2]);
  fprintf(fp, "      <CellData Scalars=\"rho\" Vectors=\"velocity\" "
              "Tensors=\"stress\">\n");
}

int
gn_cg_write_vti(const gn_cg_grid *g, const char *path, gn_errctx *e)
{
  int rc = vti_grid_check(g, path, e);
  if (rc != GN_OK)
    return rc;
  /* before the file is opened, every cell checked (vti_cell_check) */
  for (size_t k = 0; k < g->ncell; k++) {
    gn_cg_cell c;
    gn_cg_cell_get(g, k, &c);
    if ((rc = vti_cell_check(g, k, &c, path, e)) != GN_OK)
      return rc;
  }
  gni_outfile of;
  FILE *fp;
  rc = gni_outfile_fopen(&of, path, &fp, e);
  if (rc != GN_OK)
    return rc;
  fprintf(fp, "<?xml version=\"1.0\"?>\n"
              "<VTKFile type=\"ImageData\" version=\"0.1\" "
              "byte_order=\"LittleEndian\">\n");
  image_head(fp, g, NULL);
  for (int f = 0; f < F_N; f++) {
    fprintf(fp,
            "        <DataArray type=\"Float64\" Name=\"%s\" "
            "NumberOfComponents=\"%d\" format=\"ascii\">\n",
            fname[f], fcomp[f]);
    for (size_t k = 0; k < g->ncell; k++) {
      gn_cg_cell c;
      gn_cg_cell_get(g, k, &c);
      double tmp;
      const double *v = field(&c, f, &tmp);
      /* VTK's ASCII parser reads no nan: 0, with the cell's flags */
      for (int q = 0; q < fcomp[f]; q++)
        fprintf(fp, q ? " %.17g" : "%.17g", isfinite(v[q]) ? v[q] : 0.0);
      fputc('\n', fp);
    }
    fprintf(fp, "        </DataArray>\n");
  }
  fprintf(fp, "      </CellData>\n    </Piece>\n  </ImageData>\n"
              "</VTKFile>\n");
  int bad = ferror(fp) != 0;
  bad |= fclose(fp) != 0;
  rc = gni_outfile_finish(&of, !bad, e);
  if (bad)
    return gn_error_set(e, GN_EIO, path, 0, "write error");
  return rc;
}

/* ---- raw appended data ---------------------------------------------------
 * The same ImageData with every DataArray format="appended": after the XML
 * an <AppendedData encoding="raw"> element whose content, after its '_',
 * is for each array a UInt64 byte count and the array's Float64 values in
 * the machine's byte order (byte_order says which), the array's offset
 * attribute counting from the byte after the '_'.  The values are the
 * doubles themselves: nothing formatted, nan kept (binary data, unlike
 * VTK's ASCII reader, holds it). */

/* cells gathered per write: 57 doubles each, 0.9 MB */
#define RAW_CHUNK 2048

int
gn_cg_write_vti_raw(const gn_cg_grid *g, const char *path, const char *notes,
                    gn_errctx *e)
{
  int rc = vti_grid_check(g, path, e);
  if (rc != GN_OK)
    return rc;
  size_t ncomp = 0, off[F_N], total = 0;
  for (int f = 0; f < F_N; f++) {
    off[f] = total;
    total += 8 + g->ncell * (size_t)fcomp[f] * 8;
    ncomp += (size_t)fcomp[f];
  }
  size_t nchunk = g->ncell < RAW_CHUNK ? g->ncell : RAW_CHUNK;
  double *buf = malloc(ncomp * (nchunk ? nchunk : 1) * sizeof *buf);
  if (!buf)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  gni_outfile of;
  FILE *fp;
  if ((rc = gni_outfile_fopen(&of, path, &fp, e)) != GN_OK) {
    free(buf);
    return rc;
  }
  /* a pipe is refused before the XML goes into it (its reader would get
   * a file cut short) */
  off_t base = -1;
  int noseek = lseek(fileno(fp), 0, SEEK_CUR) < 0;
  if (!noseek) {
    fprintf(fp,
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"ImageData\" version=\"1.0\" "
            "byte_order=\"%s\" header_type=\"UInt64\">\n",
            gni_host_little_endian() ? "LittleEndian" : "BigEndian");
    image_head(fp, g, notes);
    for (int f = 0; f < F_N; f++)
      fprintf(fp,
              "        <DataArray type=\"Float64\" Name=\"%s\" "
              "NumberOfComponents=\"%d\" format=\"appended\" "
              "offset=\"%zu\"/>\n",
              fname[f], fcomp[f], off[f]);
    fprintf(fp, "      </CellData>\n    </Piece>\n  </ImageData>\n"
                "  <AppendedData encoding=\"raw\">\n   _");
    base = ftello(fp);
    noseek = base < 0;
  }
  int bad = noseek;
  /* the byte counts, then the arrays a chunk of cells at a time, each
   * piece at its place in its array */
  for (int f = 0; f < F_N && !bad; f++) {
    uint64_t nb = (uint64_t)g->ncell * (uint64_t)fcomp[f] * 8;
    noseek |= fseeko(fp, base + (off_t)off[f], SEEK_SET) != 0;
    bad |= noseek || fwrite(&nb, sizeof nb, 1, fp) != 1;
  }
  for (size_t k0 = 0; k0 < g->ncell && !bad; k0 += nchunk) {
    size_t m = g->ncell - k0 < nchunk ? g->ncell - k0 : nchunk;
    for (size_t j = 0; j < m; j++) {
      gn_cg_cell c;
      gn_cg_cell_get(g, k0 + j, &c);
      if ((rc = vti_cell_check(g, k0 + j, &c, path, e)) != GN_OK) {
        fclose(fp);
        gni_outfile_finish(&of, 0, NULL);
        free(buf);
        return rc;
      }
      double *p = buf;
      for (int f = 0; f < F_N; f++) {
        double tmp;
        const double *v = field(&c, f, &tmp);
        memcpy(p + j * (size_t)fcomp[f], v, (size_t)fcomp[f] * sizeof *v);
        p += m * (size_t)fcomp[f];
      }
    }
    const double *p = buf;
    for (int f = 0; f < F_N && !bad; f++) {
      size_t nv = m * (size_t)fcomp[f];
      off_t at = base + (off_t)(off[f] + 8 + k0 * (size_t)fcomp[f] * 8);
      bad |= fseeko(fp, at, SEEK_SET) != 0 || fwrite(p, 8, nv, fp) != nv;
      p += nv;
    }
  }
  free(buf);
  if (!bad)
    bad |= fseeko(fp, base + (off_t)total, SEEK_SET) != 0;
  if (!bad)
    fputs("\n  </AppendedData>\n</VTKFile>\n", fp);
  bad |= ferror(fp) != 0;
  bad |= fclose(fp) != 0;
  rc = gni_outfile_finish(&of, !bad, e);
  if (noseek)
    return gn_error_set(e, GN_EIO, path, 0,
                        "cannot seek: the appended data is written in "
                        "place (a regular file or /dev/null, not a pipe)");
  if (bad)
    return gn_error_set(e, GN_EIO, path, 0, "write error");
  return rc;
}
