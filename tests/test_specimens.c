/* The bundled thesis cases reproduce Table 3-1 of Kalliontzis (2014):
 * M [k-s^2/in], I_o [k-s^2-in], R [in], alpha [rad], Xcg [in], COR (Eq 2-15),
 * derived here from the case files' geometry (column + block, section 3.5.1).
 * Tolerance: half a unit of the table's last printed digit, except the COR:
 * the table's CORs are not rounded from the unrounded Eq 2-15 values
 * (System 2: 0.93757 is printed 0.937, i.e. truncated; System 1: 0.8990 is
 * printed 0.898, which is what Eq 2-15 gives with M = 0.0093 as in Table
 * 4-3), so the COR is held to 0.0015, one and a half units of the last
 * digit (docs/specimens.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "winkrock/case.h"

typedef struct { const char *file; double M, Io, R, alpha, Xcg, cor; } row;

int main(void) {
  const char *src = getenv("WR_SOURCE_DIR");
  const row table31[3] = {
      {"cases/system1_free_3pct.yaml", 0.0092, 17.43, 39.97, 0.176, 39.35, 0.898},
      {"cases/system2_free_3pct.yaml", 0.0092, 28.49, 51.53, 0.136, 51.05, 0.937},
      {"cases/system3_free_3pct.yaml", 0.0031, 4.64, 33.73, 0.209, 33.00, 0.875},
  };
  for (int i = 0; i < 3; ++i) {
    char path[1024], what[128];
    snprintf(path, sizeof path, "%s/%s", src ? src : ".", table31[i].file);
    wr_case c;
    wr_error err;
    if (wr_case_load(path, &c, &err) != WR_OK) {
      printf("FAIL load %s: %s\n", path, err.message);
      return 1;
    }
    wr_rigid_props p = wr_body_rigid_props(&c.model.body, c.model.units.g);
    int s = i + 1;
    snprintf(what, sizeof what, "System %d M (Table 3-1)", s);
    CHECK_NEAR(p.mass, table31[i].M, 0.00005, what);
    snprintf(what, sizeof what, "System %d I_o (Table 3-1)", s);
    CHECK_NEAR(p.I_o, table31[i].Io, 0.005, what);
    snprintf(what, sizeof what, "System %d R (Table 3-1)", s);
    CHECK_NEAR(p.R, table31[i].R, 0.005, what);
    snprintf(what, sizeof what, "System %d alpha (Table 3-1)", s);
    CHECK_NEAR(p.alpha, table31[i].alpha, 0.0005, what);
    snprintf(what, sizeof what, "System %d Xcg (Table 3-1)", s);
    CHECK_NEAR(p.cg_height, table31[i].Xcg, 0.005, what);
    snprintf(what, sizeof what, "System %d COR Eq 2-15 (Table 3-1)", s);
    CHECK_NEAR(p.cor_housner, table31[i].cor, 0.0015, what);
    /* every drift of the system describes the same body */
    for (int dr = 1; dr <= 2; ++dr) {
      char p2[1024];
      snprintf(p2, sizeof p2, "%s/cases/system%d_free_%dpct.yaml", src ? src : ".", s, dr);
      wr_case c2;
      if (wr_case_load(p2, &c2, &err) != WR_OK) {
        printf("FAIL load %s: %s\n", p2, err.message);
        return 1;
      }
      snprintf(what, sizeof what, "System %d at %d%%: same I_o and drift %d%%", s, dr, dr);
      CHECK_TRUE(fabs(wr_body_rigid_props(&c2.model.body, c2.model.units.g).I_o - p.I_o) < 1e-12 &&
                     fabs(c2.model.initial.drift - 0.01 * dr) < 1e-12,
                 what);
    }
  }
  /* the same body given directly by Table 3-1's M, I_o and Xcg (a rigid
   * body definition): R, alpha and COR follow from them alone */
  {
    const char *txt =
        "units: kip-in-s\n"
        "body:\n"
        "  rigid: {mass: 0.0092, inertia_o: 17.43, cg_y: 39.35, width: 14, height: 66, depth: 14}\n"
        "pad: {modulus: 6000, thickness: 1}\n"
        "initial: {drift: 0.03}\n";
    wr_case c;
    wr_error err;
    CHECK_TRUE(wr_case_parse_string(txt, &c, &err) == WR_OK, "rigid body by M, I_o, Xcg parses");
    wr_rigid_props p = wr_body_rigid_props(&c.model.body, c.model.units.g);
    CHECK_NEAR(p.I_o, 17.43, 1e-9, "rigid body: I_o round trip (parallel axes)");
    CHECK_NEAR(p.R, 39.97, 0.005, "rigid body: R = sqrt(b^2 + Xcg^2), Table 3-1");
    CHECK_NEAR(p.alpha, 0.176, 0.0005, "rigid body: alpha = atan(b/Xcg), Table 3-1");
    const char *bad =
        "units: kip-in-s\n"
        "body:\n"
        "  rigid: {mass: 0.0092, inertia_o: 10, cg_y: 39.35, width: 14, height: 66, depth: 14}\n"
        "pad: {modulus: 6000, thickness: 1}\n"
        "initial: {drift: 0.03}\n";
    CHECK_TRUE(wr_case_parse_string(bad, &c, &err) == WR_ERR_CASE &&
                   !strcmp(err.field, "body.rigid.inertia_o"),
               "rigid body: I_o below M R^2 is rejected naming body.rigid.inertia_o");
  }
  CHECK_DONE();
}
