/* Measured records and the data-side analysis (issue 5, parts 1-2).
 * Independent answers: polynomials (Savitzky-Golay is exact for degree <=
 * order), the forward rigid-corner relation, the known release instant and
 * offset of a synthetic record, Newton's law on the SRM's own kinematics
 * (Eq 3-17, 3-18 at the release), and the linearised SRM whose peaks obey
 * Eq 2-19 exactly with the COR it was given. */
#include <math.h>
#include <stdint.h>
#include <matio.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "winkrock/analyze.h"
#include "winkrock/case.h"
#include "winkrock/fit.h"
#include "winkrock/record.h"
#include "winkrock/rigid.h"

static wr_model_def sys1(void) { return load_case_def("cases/system1_free_3pct.yaml"); }

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

/* the record must fail with a message containing `needle` */
static void expect_error(const wr_model_def *d, const char *path, const char *needle, const char *what) {
  wr_record r;
  wr_error e;
  wr_error_clear(&e);
  wr_status st = wr_record_read(path, d, NULL, NULL, &r, &e);
  int ok = st != WR_OK && strstr(e.message, needle) != NULL;
  CHECK_TRUE(ok, what);
  if (!ok) printf("     status %s, message '%s'\n", wr_status_name(st), e.message);
  wr_record_free(&r);
}

/* A record of any length: rest at theta_r = sign theta0 for `rest` seconds,
 * then the linearised SRM's fall from rest, theta = alpha - (alpha - theta0)
 * cosh(p t') (p = 2.5 1/s, alpha = 0.176 rad: System 1, Table 3-1), to its
 * first zero crossing, then a decaying oscillation (0.3 theta0, 3 Hz, 1 s
 * decay) that comes to rest; plus a sensor offset, a drift (rad/s over the
 * whole record) and Gaussian noise (Box-Muller on a fixed LCG), 120 Hz. */
static uint64_t lcg = 12345;
static double unif(void) {
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((lcg >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2 * log(unif())) * cos(2 * M_PI * unif()); }
static void long_record_fs(wr_table *tab, double T, double rest, double sign, double theta0, double offset,
                           double drift, double noise, double fs) {
  const double p = 2.5, alpha = 0.176;
  double t4 = acosh(alpha / (alpha - theta0)) / p;
  wr_table_init(tab);
  wr_table_add_col(tab, "t", "s");
  wr_table_add_col(tab, "theta", "rad");
  for (long i = 0; i <= (long)(T * fs + 0.5); ++i) {
    double t = i / fs, tt = t - rest, th;
    if (tt <= 0) th = theta0;
    else if (tt < t4) th = alpha - (alpha - theta0) * cosh(p * tt);
    else th = -0.3 * theta0 * sin(2 * M_PI * 3 * (tt - t4)) * exp(-(tt - t4) / 1.0);
    double row[2] = {t, sign * th + offset + drift * t + noise * gauss()};
    wr_table_push(tab, row);
  }
}
static void long_record(wr_table *tab, double T, double rest, double sign, double theta0, double offset,
                        double drift, double noise) {
  long_record_fs(tab, T, rest, sign, theta0, offset, drift, noise, 120);
}

/* read `path` against `d`: it must be read, and its release found at 0.3 s
 * (the rest before the release that the test wrote) within `tol` */
static void expect_read_release(const char *path, const wr_model_def *d, double tol, const char *what_read,
                                const char *what_release) {
  wr_record r;
  wr_error e;
  wr_status st = wr_record_read(path, d, NULL, NULL, &r, &e);
  CHECK_TRUE(st == WR_OK, what_read);
  if (st == WR_OK) {
    CHECK_NEAR(r.t_release_raw, 0.3, tol, what_release);
    wr_record_free(&r);
  } else {
    printf("     %s\n", e.message);
  }
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  wr_model_def d = sys1();
  wr_error e;

  /* 1. Savitzky-Golay: exact derivatives of a cubic with order 3 (centre and
   * ends), of a quadratic with order 2 */
  {
    enum { N = 40 };
    double y[N], d1[N], d2[N], h = 0.01;
    for (int i = 0; i < N; ++i) {
      double t = i * h;
      y[i] = 1 - 2 * t + 3 * t * t - 4 * t * t * t;
    }
    wr_savgol(y, N, h, 3, 3, 1, d1, &e);
    wr_savgol(y, N, h, 3, 3, 2, d2, &e);
    double m1 = 0, m2 = 0;
    for (int i = 0; i < N; ++i) {
      double t = i * h;
      m1 = fmax(m1, fabs(d1[i] - (-2 + 6 * t - 12 * t * t)));
      m2 = fmax(m2, fabs(d2[i] - (6 - 24 * t)));
    }
    CHECK_NEAR(m1, 0, 1e-9, "SG order 3: max error of y' of a cubic (ends too)");
    CHECK_NEAR(m2, 0, 1e-7, "SG order 3: max error of y'' of a cubic");
    for (int i = 0; i < N; ++i) y[i] = 0.5 * (i * h) * (i * h);
    wr_savgol(y, N, h, 2, 2, 1, d1, &e);
    double m3 = 0;
    for (int i = 0; i < N; ++i) m3 = fmax(m3, fabs(d1[i] - i * h));
    CHECK_NEAR(m3, 0, 1e-10, "SG order 2: y' of t^2/2 is t");
    CHECK_TRUE(wr_savgol(y, 4, h, 3, 2, 1, d1, &e) == WR_ERR_INPUT, "SG rejects a record shorter than its window");
  }

  /* 2. rotation from the top displacement inverts u = -H sin th - sgn(th) b (1 - cos th) */
  {
    double H = 66, b = 7, worst = 0;
    for (double th = -0.2; th <= 0.2; th += 0.0137) {
      double u = -H * sin(th) - (th >= 0 ? 1 : -1) * b * (1 - cos(th));
      worst = fmax(worst, fabs(wr_theta_from_top(u, H, b) - th));
    }
    CHECK_NEAR(worst, 0, 1e-13, "theta from the top displacement: round trip");
  }

  /* 3. unit factors */
  {
    double f;
    CHECK_TRUE(wr_unit_factor("mm", 'L', WR_UNITS_KIP_IN_S, &f) && fabs(f - 1 / 25.4) < 1e-15, "1 mm = 1/25.4 in");
    CHECK_TRUE(wr_unit_factor("kN", 'F', WR_UNITS_KIP_IN_S, &f) && fabs(f - 1000 / 4448.2216152605) < 1e-12,
               "1 kN = 0.2248 kip");
    CHECK_TRUE(!wr_unit_factor("kip", 'L', WR_UNITS_KIP_IN_S, &f), "a force unit is not a length");
  }

  /* 4. bad files: each message names the line or the column */
  {
    expect_error(&d, "tests/no-such-record.csv", "cannot open", "unreadable file: cannot open");
    write_file("build-test-rec1.csv", "t [s],top [in]\n0,0\n0.01,abc\n");
    expect_error(&d, "build-test-rec1.csv", "line 3, column 'top'", "non-number: line and column named");
    write_file("build-test-rec2.csv", "t [s],led1_dy [in]\n0,0\n0.01,0\n");
    expect_error(&d, "build-test-rec2.csv", "missing the rotation", "missing rotation column named");
    write_file("build-test-rec3.csv", "time [s],theta [rad]\n0,0.03\n0.01,0.03\n0.01,0.03\n");
    expect_error(&d, "build-test-rec3.csv", "row 3: time", "non-monotonic time: row named");
    write_file("build-test-rec4.csv", "t [s],theta [rad]\n0,0.03\n0.01,nan\n");
    expect_error(&d, "build-test-rec4.csv", "column 'theta': not a finite", "NaN: column named");
    write_file("build-test-rec5.csv", "t [s],theta [furlong]\n0,0.03\n0.01,0.03\n");
    expect_error(&d, "build-test-rec5.csv", "unit 'furlong'", "unknown unit named");
    write_file("build-test-rec6.csv", "t [s],theta [rad]\n0,1\n0.01\n");
    expect_error(&d, "build-test-rec6.csv", "line 3: 1 fields", "short row: line named");
    /* a gap */
    FILE *f = fopen("build-test-rec7.csv", "w");
    fprintf(f, "t [s],theta [rad]\n");
    for (int i = 0; i < 100; ++i) fprintf(f, "%g,%g\n", (i < 50 ? i : i + 10) / 120.0, 0.03);
    fclose(f);
    expect_error(&d, "build-test-rec7.csv", "sampling gap", "a gap in time is named");
  }

  /* 4b. the tendon channel's noise (diagnose's stop rule reads it): a record
   * with 1 s of rest and a force of 5.5 kip + 0.02 kip Gaussian noise
   * (known), then any motion; the estimate is the robust sigma of the
   * first differences over the rest's 120 samples (its standard error
   * there ~7%: 25% is ~3.5 of them) */
  {
    uint64_t lcg_saved = lcg; /* the later records draw the same numbers as without this block */
    wr_table a;
    long_record(&a, 6, 1.0, 1, 0.02, 0, 0, 1e-5);
    wr_table tb;
    wr_table_init(&tb);
    wr_table_add_col(&tb, "t", "s");
    wr_table_add_col(&tb, "theta", "rad");
    wr_table_add_col(&tb, "tendon_force", "kip");
    for (size_t i = 0; i < a.nrows; ++i) {
      double row[3] = {wr_table_at(&a, i, 0), wr_table_at(&a, i, 1), 5.5 + 0.02 * gauss()};
      wr_table_push(&tb, row);
    }
    wr_record r;
    wr_status st2 = wr_record_from_table(&tb, "tendon noise", &d, NULL, NULL, &r, &e);
    CHECK_TRUE(st2 == WR_OK && r.tendon, "record with a tendon channel prepared");
    if (st2 == WR_OK) CHECK_NEAR(r.tendon_noise, 0.02, 0.005, "tendon noise sigma [kip] (known 0.02)");
    wr_record_free(&r);
    /* without a rest before the release: no estimate (NaN), not a number made up */
    wr_table_free(&a);
    wr_table_free(&tb);
    wr_record r0;
    wr_table c;
    wr_table_init(&c);
    wr_table_add_col(&c, "t", "s");
    wr_table_add_col(&c, "theta", "rad");
    for (int i = 0; i < 200; ++i) {
      double row[2] = {i / 120.0, 0.01 * cos(i / 10.0)};
      wr_table_push(&c, row);
    }
    wr_record_opts ro = wr_default_record_opts();
    ro.detect_release = 0;
    st2 = wr_record_from_table(&c, "no tendon", &d, NULL, &ro, &r0, &e);
    CHECK_TRUE(st2 == WR_OK && !r0.tendon && isnan(r0.tendon_noise), "no tendon channel: tendon noise NaN");
    wr_record_free(&r0);
    wr_table_free(&c);
    lcg = lcg_saved;
  }
  /* 5. a synthetic record: release found within one sample of the known
   * 0.3 s of rest, the offset of the quiet tail removed, top -> theta */
  {
    wr_model_def t = d;
    t.pad.n_springs = 8;
    t.initial.drift = 0.01; /* 1%: comes to rest within the record */
    t.solver.duration = 6;
    t.solver.rtol = 1e-5;
    wr_synth_opts so = wr_default_synth_opts();
    so.pre_time = 0.3;
    so.noise = 1e-5;
    so.offset = 2e-4;
    so.noise_len = 2e-4; /* the LEDs' [in] */
    so.top = 1;
    wr_table tab;
    wr_status st = wr_synth_record(&t, &so, &tab, &e);
    CHECK_TRUE(st == WR_OK, "synthetic record (System 1, 1%, top displacement)");
    wr_record r;
    st = wr_record_from_table(&tab, "synthetic", &t, NULL, NULL, &r, &e);
    CHECK_TRUE(st == WR_OK, "record prepared");
    if (st != WR_OK) printf("     %s\n", e.message);
    CHECK_NEAR(r.t_release_raw, 0.3, 1.0 / 120, "release instant [s] (known: 0.3 s of rest)");
    CHECK_NEAR(r.offset, 2e-4, 3e-5, "offset from the quiet tail [rad] (known 2e-4)");
    CHECK_NEAR(r.theta0, 0.01, 1e-4, "theta at release [rad] (1% drift)");
    CHECK_NEAR(r.noise, 1e-5, 0.5e-5, "noise sigma [rad] (known 1e-5)");
    CHECK_TRUE(r.from_top && r.n_leds == 4, "theta from the top channel; 4 bottom LEDs");
    /* a fit of the pad modulus from half its value. A consistency check of
     * the fit's bookkeeping, not an independent answer: the result's metrics
     * are those of its best run, kept from the search (not run again at the
     * end), so a fresh evaluation of the fitted definition must give the same
     * J bitwise (a run is deterministic); and the modulus the record was
     * sampled with (6000 ksi, the case's) comes back */
    {
      wr_model_def ds = t;
      ds.pad.modulus = 0.5 * t.pad.modulus;
      wr_fit_spec fs;
      memset(&fs, 0, sizeof fs);
      fs.np = 1;
      fs.ids[0] = WR_PAR_PAD_MODULUS;
      fs.lo[0] = fs.hi[0] = NAN;
      fs.max_evals = 16;
      wr_fit_result fr;
      wr_fit_metrics fm;
      int ok = wr_fit(&ds, NULL, &r, &fs, &fr, &e) == WR_OK;
      ok = ok && wr_fit_evaluate(&fr.def, &fr.extra, &r, 0, &fm, NULL, &e) == WR_OK;
      printf("     fit: modulus %.6g ksi, J %.9g (kept) vs %.9g (fresh run), %d runs\n", fr.value[0],
             fr.after.objective, fm.objective, fr.runs);
      CHECK_TRUE(ok && fr.after.objective == fm.objective && fr.after.nrms_theta == fm.nrms_theta,
                 "fit: the kept metrics are a fresh run's of the fitted definition (bitwise)");
      CHECK_REL(ok ? fr.value[0] : NAN, t.pad.modulus, 0.05, "fit: pad modulus from half its value [ksi]");
    }
    /* release_fixed_point (fit.h): the model released at a wrong offset
     * (5e-4 rad) comes back to the release the record's offset implies: the
     * profiled offset and the release's agree to a tenth of the noise, and
     * the offset found is the synthetic record's own (2e-4 rad, less what
     * the reader removed), as known; without the flag the release stays at
     * 5e-4 rad and J is larger */
    {
      wr_fit_extra x0 = {.profile = WR_PROFILE_OFFSET, .release_offset = 5e-4, .release_fixed_point = 1};
      wr_fit_metrics m1, m0;
      int ok = wr_fit_evaluate(&t, &x0, &r, 0, &m1, NULL, &e) == WR_OK;
      x0.release_fixed_point = 0;
      ok = ok && wr_fit_evaluate(&t, &x0, &r, 0, &m0, NULL, &e) == WR_OK;
      printf("     release fixed point: offset %.4g rad, release %.4g rad (%d runs), J %.4g; without: J %.4g\n",
             m1.used.offset, m1.used.release_offset, m1.runs, m1.objective, m0.objective);
      CHECK_NEAR(ok ? m1.used.offset - m1.used.release_offset : NAN, 0.0, 0.1 * r.noise,
                 "release fixed point: the release at the offset the run profiles");
      CHECK_NEAR(ok ? m1.used.offset : NAN, 2e-4 - r.offset, 3e-5, "release fixed point: the record's own offset (known)");
      CHECK_TRUE(ok && m0.used.release_offset == 5e-4 && m1.objective < m0.objective && m1.runs > 1 && m0.runs == 1,
                 "without it: the release stays where it was given, one run, J larger");
    }
    /* the LEDs' noise level, from their first differences over the rest
     * before the release (record.h) */
    {
      CHECK_REL(r.led_noise, so.noise_len, 0.3, "the LEDs' noise from the rest (known 2e-4 in; ~140 differences)");
    }
    /* the same record as theta: at 6 s its tail still rocks by 0.1 mrad
     * (10 x the noise; below 2% of theta0, so its mean is removed), and the
     * offset is not taken as known (offset_at_rest 0: diagnose fits it) */
    {
      wr_model_def t3 = t;
      wr_synth_opts s3 = so;
      s3.top = 0;
      wr_table tab3;
      wr_record r3;
      memset(&r3, 0, sizeof r3);
      int ok = wr_synth_record(&t3, &s3, &tab3, &e) == WR_OK;
      if (ok) ok = wr_record_from_table(&tab3, "synthetic, theta", &t3, NULL, NULL, &r3, &e) == WR_OK;
      double m = 0, v = 0;
      size_t nt = ok ? r3.n / 20 : 0;
      for (size_t i = r3.n - nt; ok && i < r3.n; ++i) m += r3.theta[i] / (double)nt;
      for (size_t i = r3.n - nt; ok && i < r3.n; ++i) v += (r3.theta[i] - m) * (r3.theta[i] - m) / (double)nt;
      CHECK_TRUE(ok && sqrt(v) > 5 * so.noise, "the tail still rocks (spread > 5 x the noise)");
      CHECK_TRUE(ok && r3.offset_removed && !r3.offset_at_rest, "its mean removed, the offset not taken as known");
      if (ok) wr_record_free(&r3);
      wr_table_free(&tab3);
    }
    /* the inputs the .mat fuzzer found (fuzz/corpus/mat/regress_*): each had
     * libmatio allocate 1.9-3.9 GB from a header field the file cannot back
     * (an element past the end of the file, a v5 layout under a "7.3" text, a
     * char variable's data tag claiming 1.9 GB); each is refused by the
     * check before libmatio, naming the variable and its byte */
    {
      /* ... and (the CI's fuzzer) a first channel of 0 samples that let the
       * next, longer one be copied past it: a heap overflow under ASan; and a
       * version word neither v5 nor 7.3, which libmatio reads as a level 4
       * file (a 1.7 GB name) */
      const char *found[5] = {"fuzz/corpus/mat/regress_oom_version_word_v4.mat","fuzz/corpus/mat/regress_oom_element_past_end.mat",
                              "fuzz/corpus/mat/regress_oom_v73_text_v5_layout.mat",
                              "fuzz/corpus/mat/regress_oom_char_data_claim.mat",
                              "fuzz/corpus/mat/regress_overflow_empty_first_channel.mat"};
      const char *says[5] = {"not a MATLAB v5/v7 file (version word 0x0001 at byte 124)","variable 3 (byte 488) claims 296 bytes, past the end",
                             "variable 1 (byte 128) claims 288 bytes, past the end",
                             "variable 4 (byte 792): its data claim 1912603392 bytes",
                             "channel 'theta' has 60 samples, the first has 0"};
      for (int k = 0; k < 5; ++k) {
        wr_record rf;
        st = wr_record_read(found[k], &t, NULL, NULL, &rf, &e);
        char what[200];
        snprintf(what, sizeof what, "fuzzer's %s refused before libmatio, naming it", strrchr(found[k], '/') + 1);
        CHECK_TRUE(st == WR_ERR_DATA && strstr(e.message, says[k]), what);
        if (!(st == WR_ERR_DATA && strstr(e.message, says[k]))) printf("     %s\n", st == WR_OK ? "(read)" : e.message);
        wr_record_free(&rf);
      }
    }
    /* the same through a .mat file (libmatio), uncompressed and zlib-
     * compressed (each variable's header is checked before libmatio reads it,
     * src/matcheck.c: the check must pass every file libmatio writes) */
    for (int zc = 0; zc < 2; ++zc) {
      enum matio_compression comp = zc ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE;
      mat_t *mf = Mat_CreateVer("build-test-rec.mat", NULL, MAT_FT_MAT5);
      for (int c = 0; c < tab.ncols && mf; ++c) {
        size_t dims[2] = {tab.nrows, 1};
        double *col = malloc(tab.nrows * sizeof *col);
        wr_table_column(&tab, c, col);
        matvar_t *v = Mat_VarCreate(tab.names[c], MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, col, 0);
        Mat_VarWrite(mf, v, comp);
        Mat_VarFree(v);
        free(col);
        char un[64];
        snprintf(un, sizeof un, "%s_unit", tab.names[c]);
        size_t ud[2] = {1, strlen(tab.units[c])};
        matvar_t *u = Mat_VarCreate(un, MAT_C_CHAR, MAT_T_UINT8, 2, ud, tab.units[c], 0);
        Mat_VarWrite(mf, u, comp);
        Mat_VarFree(u);
      }
      if (mf) Mat_Close(mf);
      wr_record rm;
      st = wr_record_read("build-test-rec.mat", &t, NULL, NULL, &rm, &e);
      CHECK_TRUE(st == WR_OK && rm.n == r.n, zc ? "zlib-compressed .mat record read, same samples"
                                                 : ".mat record read (libmatio), same samples");
      if (st != WR_OK) printf("     %s\n", e.message);
      double worst = 0;
      for (size_t i = 0; st == WR_OK && i < r.n; ++i) worst = fmax(worst, fabs(rm.theta[i] - r.theta[i]));
      CHECK_NEAR(worst, 0, 1e-12, zc ? "compressed .mat and CSV give the same theta" : ".mat and CSV give the same theta");
      wr_record_free(&rm);
    }
    wr_record_free(&r);
    wr_table_free(&tab);
  }

  /* 6. analysis of the rigid models' own series */
  {
    wr_rigid_def rd = wr_model_rigid_def(&d, WR_RIGID_SRM_LINEAR);
    rd.cor = 0.9;
    rd.duration = 3;
    rd.output_dt = 1e-3;
    wr_table tab;
    wr_status st = wr_rigid_run(&rd, &tab, &e);
    CHECK_TRUE(st == WR_OK, "linearised SRM, COR 0.9");
    wr_record r;
    wr_record_opts ro = wr_default_record_opts();
    ro.detect_release = 0; /* the model starts at the release */
    ro.remove_offset = 0;
    ro.sg_order = 3;
    /* the rigid series writes two rows at each impact (theta = 0, before and
     * after the jump) off the output grid; a record is uniformly sampled:
     * keep the rows on the 1 ms grid */
    wr_table clean;
    wr_table_init(&clean);
    for (int c = 0; c < tab.ncols; ++c) wr_table_add_col(&clean, tab.names[c], tab.units[c]);
    for (size_t i = 0; i < tab.nrows; ++i)
      if (fabs(wr_table_at(&tab, i, 0) / 1e-3 - floor(wr_table_at(&tab, i, 0) / 1e-3 + 0.5)) < 1e-6 &&
          (i == 0 || wr_table_at(&tab, i, 0) > wr_table_at(&clean, clean.nrows - 1, 0) + 1e-7))
        wr_table_push(&clean, &tab.data[i * (size_t)tab.ncols]);
    st = wr_record_from_table(&clean, "srm-linear", &d, NULL, &ro, &r, &e);
    CHECK_TRUE(st == WR_OK, "rigid series read as a record");
    if (st != WR_OK) printf("     %s\n", e.message);
    wr_analysis a;
    st = wr_analyze(&r, &d, NULL, &a, &e);
    CHECK_TRUE(st == WR_OK && a.series.nrows > 10, "analyzed");
    if (st != WR_OK || a.series.nrows <= 10) {
      printf("     %s\n", e.message);
      CHECK_DONE();
    }
    /* Eq 2-19 holds exactly for the linearised SRM: the COR that reproduces
     * the decay is the COR it was run with */
    CHECK_NEAR(a.cor_decay, 0.9, 2e-3, "Eq 2-19 inverted on linearised SRM peaks (COR given: 0.9)");
    /* Eq 3-18 at the release (theta' = 0): Fv = M (g + R theta'' sin(alpha - theta0)),
     * theta'' = -p^2 (alpha - theta0) for the linearised model (Eq 3-20) */
    wr_rigid_props rp = wr_body_rigid_props(&d.body, d.units.g);
    double th0 = d.initial.drift, acc = -rp.p * rp.p * (rp.alpha - th0);
    double fv0 = rp.mass * (d.units.g + rp.R * acc * sin(rp.alpha - th0));
    int cfv = wr_table_col(&a.series, "Fv");
    CHECK_REL(wr_table_at(&a.series, 3, cfv), fv0, 2e-3, "Fv at the release, Eq 3-18 with Eq 3-20 [kip]");
    /* equivalent damping Eq 2-17 against the closed-form decay: the
     * linearised SRM's n-th peak is Eq 2-19 with the COR it was given */
    double nh = (double)(a.sum.n_peaks - 1), r0 = th0 / rp.alpha;
    double thn = rp.alpha * (1 - sqrt(1 - pow(0.9, nh) * (1 - (1 - r0) * (1 - r0))));
    double xi = log(th0 / thn) / (M_PI * nh);
    CHECK_REL(a.xi, xi, 5e-3, "xi, Eq 2-17 with the Eq 2-19 peaks of COR 0.9");
    /* without a specimen (analyze with no --case): the same impacts and
     * decay, no energies or forces */
    wr_model_def nobody = wr_default_model_def();
    nobody.body.mass = 0;
    wr_analysis a2;
    st = wr_analyze(&r, &nobody, NULL, &a2, &e);
    CHECK_TRUE(st == WR_OK && a2.sum.n_impacts == a.sum.n_impacts && fabs(a2.cor_mean - a.cor_mean) < 1e-15 &&
                   isnan(a2.sum.impacts[0].dK) && isnan(wr_table_at(&a2.series, 3, cfv)),
               "no specimen: the same impacts and CORs; dK and forces NaN");
    wr_analysis_free(&a2);
    wr_analysis_free(&a);
    wr_record_free(&r);
    wr_table_free(&tab);
    wr_table_free(&clean);
    /* a top displacement without the specimen's geometry is refused */
    write_file("build-test-rec8.csv", "t [s],top [in]\n0,1\n0.01,1\n");
    expect_error(&nobody, "build-test-rec8.csv", "needs the specimen", "top displacement without the case: refused");
    remove("build-test-rec8.csv");
  }
  /* 6. release detection on records of any length and rest (issue 11): 3 to
   * 120 s, 0.1 to 5 s of rest, both signs, with an offset and a drift.  The
   * answers are the record's own construction: the release instant within one
   * sample, the rest level (theta0 + offset: what the rest shows) within
   * 4 sigma of the samples' median over the rest plus the drift over it, the
   * noise within 30%, and the drift at rest within 4 standard errors of a
   * least-squares slope over the rest (sigma sqrt(12 / (n R^2)), n samples
   * over R s), asserted where that error is below the drift itself (R = 5 s).
   * (The first n/20 samples gave the rest value before: a 30 s record with
   * 0.3 s of rest read "release at 0 s; theta0 nan".) */
  {
    const double Ts[4] = {3, 10, 30, 120}, rests[4] = {0.1, 0.3, 1.0, 5.0};
    const double th0 = 0.02, off = 2e-4, drift = 2e-5, sig = 1e-5;
    int n_ok = 0, n_all = 0;
    double worst_t = 0, worst_rest = 0, worst_noise = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int sg = -1; sg <= 1; sg += 2) {
          if (rests[b] > 0.5 * Ts[a]) continue;
          wr_table tab;
          long_record(&tab, Ts[a], rests[b], sg, th0, off, drift, sig);
          wr_record r;
          wr_status st = wr_record_from_table(&tab, "long", &d, NULL, NULL, &r, &e);
          wr_table_free(&tab);
          ++n_all;
          char what[160];
          snprintf(what, sizeof what, "%g s record, %g s rest, sign %+d: prepared", Ts[a], rests[b], sg);
          if (st != WR_OK) {
            CHECK_TRUE(0, what);
            printf("     %s\n", e.message);
            continue;
          }
          double dt_err = fabs(r.t_release_raw - rests[b]);
          double want_rest = sg * th0 + off + 0.5 * drift * rests[b];
          double got_rest = r.theta0 + r.offset;
          double tol_rest = 4 * sig + drift * rests[b];
          int ok = dt_err <= 1.0 / 120 && fabs(got_rest - want_rest) <= tol_rest &&
                   fabs(r.noise / sig - 1) <= 0.3;
          worst_t = fmax(worst_t, dt_err);
          worst_rest = fmax(worst_rest, fabs(got_rest - want_rest) / tol_rest);
          worst_noise = fmax(worst_noise, fabs(r.noise / sig - 1));
          if (!ok) {
            snprintf(what, sizeof what, "%g s record, %g s rest, sign %+d: release %.4f s (true %g), rest level "
                     "%.6f (true %.6f), noise %.3g", Ts[a], rests[b], sg, r.t_release_raw, rests[b], got_rest,
                     want_rest, r.noise);
            CHECK_TRUE(0, what);
          }
          n_ok += ok;
          if (rests[b] >= 5.0) {
            double se = sig * sqrt(12.0 / (rests[b] * 120 * rests[b] * rests[b]));
            snprintf(what, sizeof what, "%g s record, 5 s rest, sign %+d: drift at rest [rad/s] (true 2e-5, se %.2g)",
                     Ts[a], sg, se);
            CHECK_NEAR(r.rest_drift, drift, 4 * se, what);
          }
          wr_record_free(&r);
        }
    printf("     %d records: worst release error %.4f s, rest level %.2f of its tolerance, noise %.2f off\n",
           n_all, worst_t, worst_rest, worst_noise);
    CHECK_TRUE(n_ok == n_all && n_all >= 24,
               "release, rest level and noise right on every record of 3-120 s with 0.1-5 s of rest");
  }
  /* 7. a CSV written with a UTF-8 byte-order mark (spreadsheet exports) and
   * a number longer than 127 bytes: the time column is still found, the long
   * field read whole, and the release read as without them */
  {
    wr_table tab;
    long_record(&tab, 3, 0.3, 1, 0.02, 2e-4, 0, 1e-5);
    FILE *f = fopen("build-test-rec9.csv", "w");
    fputs("\xEF\xBB\xBFt [s],theta [rad]\n", f);
    for (size_t i = 0; i < tab.nrows; ++i) {
      if (i == 5) {
        /* and a 170-byte field: 5/120 s written as 0.000...0041666...e147
         * (cut at 127 bytes it read as 0: time not increasing) */
        fprintf(f, "0.");
        for (int z = 0; z < 148; ++z) fputc('0', f);
        fprintf(f, "4166666666666667e147,%.9g\n", wr_table_at(&tab, i, 1));
        continue;
      }
      fprintf(f, "%.9g,%.9g\n", wr_table_at(&tab, i, 0), wr_table_at(&tab, i, 1));
    }
    fclose(f);
    wr_table_free(&tab);
    expect_read_release("build-test-rec9.csv", &d, 1.0 / 120,
                        "a CSV with a UTF-8 byte-order mark and a 170-byte number is read",
                        "... and its release found (known 0.3 s)");
    remove("build-test-rec9.csv");
  }
  /* 8. .mat files: an int32 channel (integer millisecond stamps at 100 Hz, a
   * DAQ's export) is read; a variable whose header claims 1e8 samples in a
   * file of a few hundred bytes is refused before its data are read (it
   * asked for gigabytes) */
  {
    wr_table tab;
    long_record_fs(&tab, 3, 0.3, 1, 0.02, 2e-4, 0, 1e-5, 100);
    mat_t *mf = Mat_CreateVer("build-test-rec10.mat", NULL, MAT_FT_MAT5);
    size_t dims[2] = {tab.nrows, 1};
    int32_t *ms = malloc(tab.nrows * sizeof *ms);
    double *th = malloc(tab.nrows * sizeof *th);
    for (size_t i = 0; i < tab.nrows; ++i) ms[i] = (int32_t)(10 * i), th[i] = wr_table_at(&tab, i, 1);
    matvar_t *v = Mat_VarCreate("t", MAT_C_INT32, MAT_T_INT32, 2, dims, ms, 0);
    Mat_VarWrite(mf, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    v = Mat_VarCreate("theta", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, th, 0);
    Mat_VarWrite(mf, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    const char *tu = "ms", *au = "rad";
    size_t u1[2] = {1, 2}, u2[2] = {1, 3};
    v = Mat_VarCreate("t_unit", MAT_C_CHAR, MAT_T_UINT8, 2, u1, (void *)tu, 0);
    Mat_VarWrite(mf, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    v = Mat_VarCreate("theta_unit", MAT_C_CHAR, MAT_T_UINT8, 2, u2, (void *)au, 0);
    Mat_VarWrite(mf, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    Mat_Close(mf);
    free(ms);
    free(th);
    wr_table_free(&tab);
    expect_read_release("build-test-rec10.mat", &d, 0.01, ".mat with an int32 time channel in ms is read",
                        "... and its release found (known 0.3 s, 100 Hz)");
    wr_record r;
    wr_status st;
    /* a small double vector whose dimensions are then patched to 1e8 x 1 */
    mf = Mat_CreateVer("build-test-rec11.mat", NULL, MAT_FT_MAT5);
    double small[4] = {0, 1, 2, 3};
    size_t d4[2] = {4, 1};
    v = Mat_VarCreate("t", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d4, small, 0);
    Mat_VarWrite(mf, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    Mat_Close(mf);
    FILE *f = fopen("build-test-rec11.mat", "r+b");
    /* 128-byte header, miMATRIX tag (8), array flags (16), dimensions tag (8): dims[0] at 160 */
    int32_t big = 100000000;
    fseek(f, 160, SEEK_SET);
    fwrite(&big, sizeof big, 1, f);
    fclose(f);
    st = wr_record_read("build-test-rec11.mat", &d, NULL, NULL, &r, &e);
    CHECK_TRUE(st == WR_ERR_DATA && strstr(e.message, "claims"),
               ".mat variable claiming 1e8 samples in a tiny file -> refused, naming it");
    if (st == WR_OK) wr_record_free(&r);
    printf("     %s\n", st == WR_OK ? "(read)" : e.message);
    remove("build-test-rec10.mat"), remove("build-test-rec11.mat");
  }
  remove("build-test-rec1.csv"), remove("build-test-rec2.csv"), remove("build-test-rec3.csv");
  remove("build-test-rec4.csv"), remove("build-test-rec5.csv"), remove("build-test-rec6.csv");
  remove("build-test-rec7.csv"), remove("build-test-rec.mat");
  CHECK_DONE();
}
