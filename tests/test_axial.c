/* Axial modes of the column (flexible.axial_modes; docs/axial.md).
 * Independent answers:
 *  - a uniform fixed-free bar: omega_k = (2k - 1) pi / (2 H) sqrt(EA / mu),
 *    and int psi_1 dm = mu 2H/pi (psi_1 = sin(pi y / 2H), top = 1);
 *  - a massless-ish bar with a tip mass M_t: beta tan beta = mu H / M_t,
 *    omega_1 = beta / H sqrt(EA / mu) (the classical frequency equation);
 *  - the analytic Jacobian against difference quotients (axial modes alone
 *    and with bending modes, moving and deflected);
 *  - conservation of energy with undamped axial modes (Lagrangian coupling);
 *  - EA -> infinity recovers the rigid column;
 *  - bad input named: axial modes with tendons, negative damping. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "common.h"
#include "jacobian_check.h"
#include "winkrock/modes.h"

/* System 1 (the block at 36.5-48.5 in), by geometry, with axial modes */
static wr_model_def system1_axial(int bending, int axial, double modulus) {
  return column_block_def(36.5, bending, axial, modulus);
}

static double run_first_quarter(wr_model_def d, double *bal, double *dmodal) {
  wr_model *m;
  wr_error err;
  if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); exit(1); }
  wr_result r;
  if (wr_model_run(m, &r, &err) != WR_OK) printf("run: %s\n", err.message);
  const wr_table *t = &r.series;
  int ct = wr_table_col(t, "theta"), cd = wr_table_col(t, "D_modal");
  double tz = NAN;
  for (size_t i = 1; i < t->nrows && isnan(tz); ++i) {
    double a = wr_table_at(t, i - 1, ct), b = wr_table_at(t, i, ct);
    if (a * b < 0) {
      double ta = wr_table_at(t, i - 1, 0), tb = wr_table_at(t, i, 0);
      tz = ta + (tb - ta) * a / (a - b);
    }
  }
  if (bal) *bal = r.stats.max_balance_error;
  if (dmodal) *dmodal = wr_table_at(t, t->nrows - 1, cd);
  wr_result_free(&r);
  wr_model_destroy(m);
  return tz;
}


/* column `name` (its header's name before " [") of a CSV the CLI wrote: up to
 * nmax values; returns the count, -1 if the file or column is missing */
static int csv_column(const char *path, const char *name, double *out, int nmax) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[8192];
  int col = -1, n = 0;
  if (fgets(line, sizeof line, f)) {
    int k = 0;
    for (char *tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), ++k)
      if (!strncmp(tok, name, strlen(name)) && (tok[strlen(name)] == ' ' || !tok[strlen(name)])) col = k;
  }
  while (col >= 0 && n < nmax && fgets(line, sizeof line, f)) {
    char *p = line;
    for (int k = 0; k < col && p; ++k) p = strchr(p, ','), p = p ? p + 1 : NULL;
    if (!p) break;
    out[n++] = strtod(p, NULL);
  }
  fclose(f);
  return col >= 0 ? n : -1;
}

/* `winkrock run` of System 1 free at 3% (the bundled case, ALPHA 0, 1.3 s)
 * with `pad_extra` and `solver_extra` in those sections (replacing the keys
 * they set) and `flexible` before its initial section, into dir/out */
static int run_cli_case(const char *dir, const char *pad_extra, const char *solver_extra, const char *flexible) {
  const char *cli = getenv("WR_CLI");
  if (!cli) return -1;
  char path[600], cmd[2000];
  snprintf(path, sizeof path, "%s/case.yaml", dir);
  FILE *in = fopen("cases/system1_free_3pct.yaml", "r"), *out = fopen(path, "w");
  if (!in || !out) return -1;
  char line[1024];
  while (fgets(line, sizeof line, in)) {
    if (!strncmp(line, "  rayleigh_alpha:", 17)) continue;
    /* a pad key the extra lines set replaces the case's */
    const char *colon = strchr(line, ':');
    if (colon && line[0] == ' ' && line[1] == ' ' && line[2] != ' ') {
      char key[64];
      snprintf(key, sizeof key, "%.*s:", (int)(colon - line), line);
      if (strstr(pad_extra, key) || strstr(solver_extra, key)) continue;
    }
    if (!strncmp(line, "  duration:", 11)) snprintf(line, sizeof line, "  duration: 1.3\n");
    if (!strncmp(line, "  output_rate:", 14)) snprintf(line, sizeof line, "  output_rate: 5000\n");
    if (!strncmp(line, "initial:", 8)) fputs(flexible, out);
    fputs(line, out);
    if (!strncmp(line, "pad:", 4)) fputs(pad_extra, out);
    if (!strncmp(line, "solver:", 7)) fputs(solver_extra, out);
  }
  fclose(in);
  fclose(out);
  snprintf(cmd, sizeof cmd, "'%s' run '%s' --out '%s/out' --quiet > /dev/null 2>&1", cli, path, dir);
  return system(cmd);
}

int main(void) {
  /* ---- modes against closed forms ---- */
  {
    wr_geometry_def ge;
    memset(&ge, 0, sizeof ge);
    ge.width = 14; ge.height = 66; ge.depth = 14; ge.mass = 1.18 / 386.089;
    wr_flex_def f = wr_default_flex_def();
    f.modulus = 3825;
    f.elements = 400;
    wr_modes md;
    wr_error err;
    CHECK_TRUE(wr_column_axial_modes(&ge, &f, 3, 0.0, &md, &err) == WR_OK, "axial modes of a bare column");
    double H = 66, mu = ge.mass / H, EA = 3825 * 14 * 14, c = sqrt(EA / mu);
    for (int k = 0; k < 3; ++k) {
      char what[96];
      snprintf(what, sizeof what, "bare bar: omega_%d = (2k-1) pi/(2H) sqrt(EA/mu)", k + 1);
      CHECK_REL(md.omega[k], (2 * k + 1) * M_PI / (2 * H) * c, 2e-5, what);
    }
    printf("     bare column: f_1 = %.1f Hz\n", md.omega[0] / (2 * M_PI));
    CHECK_REL(md.s_trans[0], mu * 2 * H / M_PI, 1e-5, "bare bar: int psi_1 dm = mu 2H/pi");
    CHECK_REL(md.modal_mass[0], mu * H / 2, 1e-5, "bare bar: modal mass mu H/2 (top = 1)");
    wr_modes_free(&md);
    /* a tip mass (a thin block centred at the top) */
    double Mt = 2.38 / 386.089;
    ge.n_blocks = 1;
    ge.blocks[0] = (wr_block_def){14, 2e-6, 14, Mt, 0.0, H - 1e-6};
    CHECK_TRUE(wr_column_axial_modes(&ge, &f, 1, 0.0, &md, &err) == WR_OK, "axial modes with a tip mass");
    /* beta tan beta = mu H / Mt, by bisection on (0, pi/2) */
    double r = mu * H / Mt, lo = 1e-9, hi = M_PI / 2 - 1e-12;
    for (int it = 0; it < 200; ++it) {
      double mid = 0.5 * (lo + hi);
      if (mid * tan(mid) < r) lo = mid; else hi = mid;
    }
    double beta = 0.5 * (lo + hi);
    CHECK_REL(md.omega[0], beta / H * c, 2e-5, "tip mass: omega_1 = beta/H sqrt(EA/mu), beta tan beta = mu H/M_t");
    wr_modes_free(&md);
  }
  /* ---- Jacobian: axial modes alone, and with bending modes ---- */
  for (int nb = 0; nb <= 2; nb += 2) {
    wr_model_def d = system1_axial(nb, 2, 3825);
    d.pad.damping_ratio = 0.1;
    d.body.cg_x = 0.3; /* an offset CG: the rotation coupling c_k = -cg_x S_k is not zero */
    wr_model *m;
    wr_error err;
    if (wr_model_create(&d, &m, &err) != WR_OK) { printf("%s\n", err.message); return 1; }
    double *y, *yp;
    if (modal_state(m, 0.02, 1e-4, &y, &yp) != 0) { printf("static state failed\n"); return 1; }
    CHECK_TRUE(m->flx.n == nb + 2 && m->flx.axial[nb] && m->flx.axial[nb + 1] && (nb == 0 || !m->flx.axial[0]),
               "modes: bending first, then axial");
    double scale, e = max_jac_error(m, y, yp, 1e3, &scale);
    char what[96];
    snprintf(what, sizeof what, "Jacobian with 2 axial and %d bending modes vs difference quotients", nb);
    CHECK_NEAR(e, 0.0, 1e-5, what);
    free(y); free(yp);
    wr_model_destroy(m);
  }
  /* ---- energy: no damping anywhere ---- */
  {
    wr_model_def d = system1_axial(1, 2, 3825);
    d.pad.law = WR_DASHPOT_NONE;
    d.pad.friction = 0.0;
    d.flex.damping[0] = 0.0;
    d.flex.axial_damping = 0.0;
    d.solver.rtol = 1e-10;
    d.solver.atol_angle = 1e-12;
    d.solver.duration = 0.5;
    double bal;
    (void)run_first_quarter(d, &bal, NULL);
    CHECK_NEAR(bal, 0.0, 1e-4, "energy conserved with 2 undamped axial modes and a bending mode (0.5 s, rtol 1e-10)");
  }
  /* ---- EA -> infinity: the rigid column; damped axial modes dissipate ---- */
  {
    wr_model_def rigid = system1_axial(0, 0, 0);
    rigid.solver.duration = 0.6;
    wr_model_def stiff = system1_axial(0, 2, 3825e6);
    stiff.solver.duration = 0.6;
    double bal, dm;
    double t0 = run_first_quarter(rigid, NULL, NULL), t1 = run_first_quarter(stiff, &bal, &dm);
    CHECK_REL(t1, t0, 1e-5, "EA x 1e6: the first quarter period of the rigid column");
    wr_model_def soft = system1_axial(0, 2, 3825);
    soft.solver.duration = 0.6;
    double t2 = run_first_quarter(soft, &bal, &dm);
    printf("     T/4 rigid %.6f s, EA x 1e6 %.6f s, concrete %.6f s; D_modal %.4g kip in, balance %.3g\n", t0, t1, t2, dm,
           bal);
    CHECK_TRUE(dm > 0 && bal < 1e-3, "concrete column: the damped axial modes dissipate, balance closed");
  }
  /* ---- the CLI's bounce and energy columns (cli/main.c: flight, E_ratio) ---- */
  {
    char dir[] = "/tmp/wr_test_axial_XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char p_imp[700], p_half[700], p_ser[700];
    snprintf(p_imp, sizeof p_imp, "%s/out/winkler_impacts.csv", dir);
    snprintf(p_half, sizeof p_half, "%s/out/winkler_half_cycles.csv", dir);
    snprintf(p_ser, sizeof p_ser, "%s/out/winkler_series.csv", dir);
    static double fl[64], er[64], ti[64], tp[64], ts[20000], fv[20000];
    int ni;
    /* a conservative model (no pad damping, no friction, no ALPHA; rtol
     * 1e-10, as test_energy): every half cycle keeps its energy, the
     * conservation law, whatever the body does between (this one bounces on
     * its undamped pad) */
    CHECK_TRUE(run_cli_case(dir, "  damping_law: none\n  friction: 0\n  tangential_ratio: 0\n",
                            "  rtol: 1.0e-10\n  atol: 1.0e-12\n", "") == 0,
               "CLI: a conservative System 1 runs (balance within its tolerance)");
    int nh = csv_column(p_half, "E_ratio", er, 64);
    double worst = 0;
    for (int i = 1; i < nh; ++i) worst = fmax(worst, fabs(er[i] - 1));
    printf("     conservative: %d half cycles, max |E_ratio - 1| %.3g\n", nh, worst);
    CHECK_TRUE(nh >= 4 && worst < 1e-4, "CLI: E_ratio = 1 per half cycle for a conservative model (rtol 1e-10)");
    /* the axial mode: the flight column is the time with Fv <= 0 from each
     * impact to the next peak, recomputed here from the series */
    CHECK_TRUE(run_cli_case(dir, "", "", "flexible:\n  modulus: 3825\n  axial_modes: 1\n") == 0,
               "CLI: System 1 with an axial mode runs");
    ni = csv_column(p_imp, "flight", fl, 64);
    int nt = csv_column(p_imp, "t", ti, 64);
    nh = csv_column(p_half, "t_peak", tp, 64);
    int ns = csv_column(p_ser, "t", ts, 20000), nf = csv_column(p_ser, "Fv", fv, 20000);
    CHECK_TRUE(ni >= 2 && nt == ni && nh >= ni && ns > 100 && nf == ns, "CLI: the tables read back");
    double mism = 0;
    for (int i = 0; i < ni && i + 1 < nh; ++i) {
      double f = 0;
      for (int r = 1; r < ns; ++r)
        if (ts[r - 1] >= ti[i] && ts[r] <= tp[i + 1] && fv[r - 1] <= 0 && fv[r] <= 0) f += ts[r] - ts[r - 1];
      mism = fmax(mism, fabs(f - fl[i]));
    }
    printf("     axial mode: flight after impact 1 %.4f s; largest mismatch with the series %.3g s\n", fl[0], mism);
    CHECK_TRUE(fl[0] > 0.005 && mism < 1e-9, "CLI: flight = the time every spring is open after the impact (the series' Fv)");
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) printf("     (could not remove %s)\n", dir);
  }
  /* ---- bad input ---- */
  {
    wr_model_def d = system1_axial(0, 2, 3825);
    d.n_tendons = 1;
    d.tendons[0] = (wr_tendon_def){0, 66, 0, -114, 0.217 * 29000, 0, 5.5, 0, 0};
    wr_model *m;
    wr_error err;
    CHECK_TRUE(wr_model_create(&d, &m, &err) != WR_OK && strstr(err.field, "flexible.axial_modes"),
               "axial modes with tendons: refused, naming flexible.axial_modes");
    d = system1_axial(0, 2, 3825);
    d.flex.axial_damping = -0.1;
    CHECK_TRUE(wr_model_create(&d, &m, &err) != WR_OK && strstr(err.field, "flexible.axial_damping"),
               "a negative axial damping: refused, naming flexible.axial_damping");
  }
  CHECK_DONE();
}
