/* test-poly.c -- gn_poly: moments, Omega, C, g3 (Eq. 8 and exact), limits
 * and error paths.
 *
 * References: mpmath at 50 digits (tests/gen/poly-ref.py), by methods
 * independent of lib/poly.c: the textbook moment formula (not the expm1
 * quotients), the slides' Omega as written (not the rewritten form), and
 * mpmath.quad (tanh-sinh) for the integrals (not GSL QAGS/QAGI).  Checks in
 * GSL's style: the status, |val - ref| <= err, and err small.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>

#include <gsl/gsl_errno.h>

#include <granum/gn_poly.h>
#include "tap.h"

#define EPS DBL_EPSILON

/* ---- reference values: tests/gen/poly-ref.py (mpmath, 50 digits) ---- */
/* power family f ~ r^k, <r> = 1: k, w, {<r^1..5>, g3 Eq. 8 (1.077, 0.2629),
 * g3 Eq. 8 (exact constants), g3 exact integral, C/cs = <4 pi/Omega>} */
static const struct {
  double k, w, v[9];
} power_ref[] = {
  { 0,
    1.000000000001,
    { 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 14.928203230275509174 } },
  { 0,
    1.000001,
    { 1.0, 1.0000000000000833332, 1.0000000000002499997, 1.0000000000004999995,
      1.0000000000008333325, 1.0000000000002692497, 1.0000000000002693373,
      1.0000000000002693373, 14.928203230275836216 } },
  { 0,
    1.01,
    { 1.0, 1.0000082506208592197, 1.000024751862577659, 1.0000495038476862582,
      1.0000825068212468978, 1.000026657213274182, 1.0000266658828990221,
      1.0000266658844786411, 14.92823560983792407 } },
  { 0,
    1.5,
    { 1.0, 1.0133333333333333333, 1.04, 1.08032, 1.1349333333333333333,
      1.0417160891508810603, 1.0417296225899746597, 1.0417336913435144726,
      14.980512452134119394 } },
  { 0,
    2.0,
    { 1.0, 1.037037037037037037, 1.1111111111111111111, 1.224691358024691358,
      1.3827160493827160494, 1.1098031390644428876, 1.109838608155395346,
      1.1098693948072213431, 15.073415289387790613 } },
  { 0,
    3.0,
    { 1.0, 1.0833333333333333333, 1.25, 1.5125, 1.8958333333333333333,
      1.2247514046432736139, 1.2248234280345425219, 1.2249760423483493548,
      15.254479142214474305 } },
  { 0,
    5.0,
    { 1.0, 1.1481481481481481481, 1.4444444444444444444, 1.9283950617283950617,
      2.6790123456790123457, 1.3565416260364142125, 1.3566547123669148442,
      1.3571402469403363323, 15.506864029866839408 } },
  { 0,
    10.0,
    { 1.0, 1.223140495867768595, 1.6694214876033057851, 2.4284680008196161464,
      3.6795300867427088314, 1.4803275281715697868, 1.4804782412583036625,
      1.4816522184799899764, 15.796436846815130812 } },
  { 0,
    100.0,
    { 1.0, 1.3202627193412410548, 1.9607881580237231644, 3.1061990929671700958,
      5.1257410780110293828, 1.610722873269187125, 1.6109121320337468423,
      1.6139806876359433864, 16.162430561542253061 } },
  { 0,
    10000.0,
    { 1.0, 1.3332000266626671999, 1.9996000799880015998, 3.1990402239584070389,
      5.3312005865386911957, 1.6262054770643560618, 1.6263992351371494331,
      1.62998435297425637, 16.208681258320947557 } },
  { 0,
    1e+200,
    { 1.0, 1.3333333333333333333, 2.0, 3.2, 5.3333333333333333333,
      1.6263630512734070919, 1.626556855052456192, 1.6301492192495142773,
      16.209138999323173594 } },
  { 1,
    1.000000000001,
    { 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 14.928203230275509174 } },
  { 1,
    1.000001,
    { 1.0, 1.0000000000000833332, 1.0000000000002499997, 1.0000000000004999995,
      1.0000000000008333325, 1.0000000000002692497, 1.0000000000002693373,
      1.0000000000002693373, 14.928203230275836216 } },
  { 1,
    1.01,
    { 1.0, 1.0000082504166437942, 1.0000247511682472341, 1.0000495022956523941,
      1.0000825039622246825, 1.0000266562251481857, 1.0000266648944746442,
      1.0000266648960542142, 14.928235609031240532 } },
  { 1,
    1.5,
    { 1.0, 1.0128116343490304709, 1.0382344365067794139, 1.0763686397434028284,
      1.1276040060537621015, 1.0393747118956669488, 1.0393875398081925084,
      1.039391411680022754, 14.978452724034153194 } },
  { 1,
    2.0,
    { 1.0, 1.033163265306122449, 1.0981049562682215743, 1.1955174927113702624,
      1.327965494819335481, 1.0943867048256031382, 1.0944175445908275249,
      1.0944444105090302235, 15.058136105162797766 } },
  { 1,
    3.0,
    { 1.0, 1.0650887573964497041, 1.189622212107419208, 1.3764223941738734638,
      1.6350521786605957328, 1.1650534499973859563, 1.165107651556601616,
      1.1652200773780193162, 15.182671658961921689 } },
  { 1,
    5.0,
    { 1.0, 1.0957336108220603538, 1.2740962035514081434, 1.5416400926454298278,
      1.9182679171010994054, 1.2180095350323789507, 1.2180815319309767506,
      1.2183593159977010948, 15.301329091070991019 } },
  { 1,
    10.0,
    { 1.0, 1.1158692476260043828, 1.3270990859376542357, 1.6439438434051290151,
      2.0946021489401633904, 1.2456958430423601089, 1.2457773476546464273,
      1.2462534563747675137, 15.378255372942759734 } },
  { 1,
    100.0,
    { 1.0, 1.1248897385294771692, 1.3497340625631654873, 1.6870005486136979644,
      2.1687859740780539386, 1.256026238797148726, 1.2561113800549844432,
      1.2567542885857681812, 15.411772125903273834 } },
  { 1,
    10000.0,
    { 1.0, 1.1249999887522498875, 1.3499999730040501349, 1.687499949381750506,
      2.1696427703679923728, 1.2561380101596062016, 1.2562231916467983187,
      1.25687034017296526, 15.412154743711094951 } },
  { 2,
    1.000000000001,
    { 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 14.928203230275509174 } },
  { 2,
    1.000001,
    { 1.0, 1.0000000000000833332, 1.0000000000002499997, 1.0000000000004999995,
      1.0000000000008333325, 1.0000000000002692497, 1.0000000000002693373,
      1.0000000000002693373, 14.928203230275836216 } },
  { 2,
    1.01,
    { 1.0, 1.0000082501307556772, 1.0000247502289081699, 1.0000495002536199285,
      1.00008250028656894, 1.0000266549731905563, 1.0000266636421328252,
      1.0000266636437123438, 14.928235607904033059 } },
  { 2,
    1.5,
    { 1.0, 1.0121341222879684418, 1.0360363458588310659, 1.0716226492299318881,
      1.1190710537247329843, 1.0366962939492171513, 1.0367082962517475413,
      1.0367119652717115161, 14.9757838114625817 } },
  { 2,
    2.0,
    { 1.0, 1.0287407407407407407, 1.0840493827160493827, 1.1654964791952446273,
      1.2740926078341716202, 1.0793460770314183074, 1.0793722453734566145,
      1.0793953068574911768, 15.040743053395231624 } },
  { 2,
    3.0,
    { 1.0, 1.0486666666666666667, 1.1391851851851851852, 1.2705402116402116402,
      1.4456802469135802469, 1.1199600620594786675, 1.1200000715479106333,
      1.1200795720148447309, 15.118301575195144467 } },
  { 2,
    5.0,
    { 1.0, 1.0611878150339688801, 1.1718392645414341667, 1.3307281048757922385,
      1.5425798919882696675, 1.1395801911893816042, 1.13962713218667808,
      1.1397789142592284867, 15.166584388045055877 } },
  { 2,
    10.0,
    { 1.0, 1.0658024938407432102, 1.1831697326098741537, 1.3509780997142396046,
      1.5747225891867268724, 1.1453651425614364473, 1.1454142051680775506,
      1.1456139273792758962, 15.184103228114826845 } },
  { 2,
    100.0,
    { 1.0, 1.0666656212266457579, 1.1851828503702999727, 1.3544933451890739459,
      1.5802406716141059102, 1.1462846390561646663, 1.1463340498503730112,
      1.146549257562723778, 15.187293615882687003 } },
  { 2,
    10000.0,
    { 1.0, 1.0666666666656002133, 1.1851851851828151704, 1.3544973544932915471,
      1.580246913573926716, 1.1462856244309872153, 1.1463350356085518735,
      1.1465502827554716486, 15.187297205545176353 } },
  { -3,
    1.000000000001,
    { 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 14.928203230275509174 } },
  { -3,
    1.000001,
    { 1.0, 1.0000000000000833332, 1.0000000000002499997, 1.0000000000004999995,
      1.0000000000008333325, 1.0000000000002692497, 1.0000000000002693373,
      1.0000000000002693373, 14.928203230275836216 } },
  { -3,
    1.01,
    { 1.0, 1.0000082507433923263, 1.0000247524752475248, 1.0000495055631800805,
      1.0000825104973570832, 1.0000266585942587576, 1.0000266672642637731,
      1.0000266672658435241, 14.92823561033452633 } },
  { -3,
    1.5,
    { 1.0, 1.0136627702704109549, 1.0416666666666666667, 1.0850694444444444444,
      1.1453510802469135802, 1.0453800090254341734, 1.0453945354770128382,
      1.04539919158591284, 14.981847456727754241 } },
  { -3,
    2.0,
    { 1.0, 1.0397207708399179641, 1.125, 1.265625, 1.4765625,
      1.1391604635897230417, 1.1392036532507871039, 1.1392484236698090509,
      15.084288657496876615 } },
  { -3,
    3.0,
    { 1.0, 1.0986122886681096914, 1.3333333333333333333, 1.7777777777777777778,
      2.5679012345679012346, 1.391094886869991569, 1.3912077066292777069,
      1.391565291720478479, 15.316355348754998507 } },
  { -3,
    5.0,
    { 1.0, 1.207078434325575281, 1.8, 3.24, 6.696, 2.0447309643620689158,
      2.0449912370897352466, 2.047350676897868025, 15.745322876577472989 } },
  { -3,
    10.0,
    { 1.0, 1.4071353346074723625, 3.025, 9.150625, 33.8573125,
      4.3320982986598024627, 4.3327062320108179913, 4.3496328958067309685,
      16.539902911828081389 } },
  { -3,
    100.0,
    { 1.0, 2.3491019635595819605, 25.5025, 650.37750625, 2.18982106354375e+4,
      177.15416030000471429, 177.15701031197598451, 179.38906667826275106,
      20.300530265301621621 } },
  { -3,
    10000.0,
    { 1.0, 4.6060913121379039676, 2.500500025e+3, 6.252500375025000625e+6,
      2.0843752291958356251e+10, 1.1256789130748378989e+6,
      1.1256611878377001365e+6, 1.1376115590145836144e+6,
      29.327533992209234409 } },
};
/* uniform, w = inf: g3_eq8 paper 1.6263630512734070919
 * exact-constants 1.626556855052456192, g3 1.6301492192495142773,
 * C/cs 16.209138999323173594 */
static const double uniform_inf_ref[4]
    = { 1.6263630512734070919, 1.626556855052456192, 1.6301492192495142773,
        16.209138999323173594 };
/* log-normal, <r> = 1: sigma, {<r^1..5>, g3, C/cs}; moments and integrals
 * by mpmath.quad over r (not the closed form) */
static const struct {
  double sigma, v[7];
} lognormal_ref[] = {
  { 1.0e-8,
    { 1.0, 1.0000000000000001, 1.0000000000000003, 1.0000000000000006,
      1.000000000000001, 1.0000000000000003232, 14.928203230275509567 } },
  { 0.1,
    { 1.0, 1.0100501670841680587, 1.030454533953516859, 1.0618365465453596293,
      1.1051709180756476371, 1.0331339515709758321, 14.967648343571543656 } },
  { 0.3,
    { 1.0, 1.0941742837052103506, 1.3099644507332473377, 1.7160068621848583915,
      2.4596031111569495, 1.3683109128232279306, 15.298061910005660844 } },
  { 0.5,
    { 1.0, 1.2840254166877414841, 2.1170000166126746685, 4.4816890703380648226,
      12.182493960703473438, 2.6746915496062702433, 16.045124436251771887 } },
  { 1.0,
    { 1.0, 2.7182818284590452354, 20.085536923187667741, 403.42879349273512261,
      2.2026465794806716517e+4, 209.4686614979615455, 21.722636542946866333 } },
};
/* discrete: {1, 2} with fractions {0.5, 0.5}; {0.5, 1, 3} with
 * {0.2, 0.5, 0.3}; {1}: {<r^1..5>, Eq. 8 paper, Eq. 8 exact, g3, C/cs} */
static const double discrete_ref[3][9] = {
  { 1.5, 2.5, 4.5, 8.5, 16.5, 1.2712973258914594781, 1.2713858018707354392,
    1.2715288113678027553, 15.363543026928590072 },
  { 1.4999999999999999722, 3.2499999999999999029, 8.6249999999999997016,
    24.812499999999999101, 73.406249999999997303, 2.0033946574804444274,
    2.0036821068164728545, 2.0056068641550916467, 16.672635724287958322 },
  { 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 14.928203230275509174 },
};
/* Omega(r) for <r> = 1, from the slides' form at 50 (600) digits */
static const double omega_ref[][2] = {
  { 0.0, 6.2831853071795864769 },
  { 0.25, 2.5132741228718345908 },
  { 1.0, 0.84178721447693292514 },
  { 3.0, 0.1995172932191686315 },
  { 1000.0, 3.135319662774692339e-6 },
  { 100000000.0, 3.1415925907579411877e-16 },
  { 1e+150, 3.1415926535897933589e-300 },
};
/* Eq. 7, <r> = 1: w, n, <r^n> (non-integer and negative n) */
static const double moment_ref[][3] = {
  { 3.0, -1, 1.0986122886681096914 },
  { 3.0, -0.5, 1.0352761804100830494 },
  { 3.0, 0.5, 0.98904261099607320763 },
  { 3.0, 2.5, 1.1557501695137984572 },
  { 1.000000001, -1, 1.0000000000000000001 },
  { 1.000000001, -0.5, 1.0 },
  { 1.000000001, 0.5, 0.99999999999999999999 },
  { 1.000000001, 2.5, 1.0000000000000000002 },
};

/* status OK, |val - ref| <= err, err <= maxrel*|ref| + maxabs */
static void
check(int st, const gn_result *r, double ref, double maxrel, double maxabs,
      const char *name)
{
  int ok = st == GN_OK && isfinite(r->val) && isfinite(r->err) && r->err >= 0
           && fabs(r->val - ref) <= r->err + maxabs
           && r->err <= maxrel * fabs(ref) + maxabs;
  tap_ok(ok, "%s", name);
  if (!ok)
    tap_diag("status %d (%s), got %.17g +- %.3g, ref %.17g, diff %.3g", st,
             gn_strerror(st), r->val, r->err, ref, r->val - ref);
}

static void
test_constants(void)
{
  /* the slides' definitions evaluated in double against the macros */
  double a2 = 0.5 * (1.0 - sqrt(3.0) / 2.0);
  double B2 = sqrt(3.0) / (24.0 * a2);
  double C2 = B2 * (B2 - 5.0 / 6.0);
  tap_near(GN_POLY_A2, a2, 4 * EPS, 0, "a2 = (1 - sqrt3/2)/2");
  tap_near(GN_POLY_B2, B2, 4 * EPS, 0, "B2 = sqrt3/(24 a2)");
  tap_near(GN_POLY_C2, C2, 16 * EPS, 0, "C2 = B2 (B2 - 5/6)");
  tap_near(GN_POLY_B2, 0.5 + 1.0 / sqrt(3.0), 2 * EPS, 0,
           "B2 = 1/2 + 1/sqrt3 (closed form)");
  tap_near(GN_POLY_C2, (3.0 + sqrt(3.0)) / 18.0, 2 * EPS, 0,
           "C2 = (3 + sqrt3)/18 (closed form)");
  tap_near(GN_POLY_B2_PAPER, GN_POLY_B2, 5e-4, 0,
           "the paper's B2 = 1.077 is B2 rounded");
  tap_near(GN_POLY_C2_PAPER, GN_POLY_C2, 5e-5 / 0.26, 0,
           "the paper's C2 = 0.2629 is C2 rounded");
  /* Omega(<r>) = 4 pi a2 */
  tap_near(gn_poly_solid_angle(1.0, 1.0), 4 * M_PI * GN_POLY_A2, 8 * EPS, 0,
           "Omega(<r>) = 4 pi a2");
}

static void
test_omega(void)
{
  char name[128];
  for (size_t i = 0; i < sizeof omega_ref / sizeof omega_ref[0]; i++) {
    gn_result r;
    int st = gn_poly_solid_angle_e(omega_ref[i][0], 1.0, &r);
    snprintf(name, sizeof name, "Omega(%g) vs mpmath", omega_ref[i][0]);
    check(st, &r, omega_ref[i][1], 16 * EPS, 0, name);
  }
  /* homogeneity: Omega(r, R) depends on r/R only */
  tap_near(gn_poly_solid_angle(7.5, 2.5), gn_poly_solid_angle(3.0, 1.0),
           4 * EPS, 0, "Omega(7.5; <r> = 2.5) = Omega(3; 1)");
  /* C(r) = 4 pi cs/Omega(r) */
  tap_near(gn_poly_coord_r(3.0, 1.0, 0.8), 4 * M_PI * 0.8 / omega_ref[3][1],
           16 * EPS, 0, "C(r) = 4 pi cs/Omega(r)");
  gn_result r;
  tap_ok(gn_poly_solid_angle_e(1e200, 1.0, &r) == GN_ERANGE && isnan(r.val),
         "Omega(1e200) underflows: GN_ERANGE, NaN");
  tap_ok(gn_poly_solid_angle_e(-1e-300, 1.0, &r) == GN_EDOM && isnan(r.val),
         "Omega(r < 0): GN_EDOM");
  tap_ok(gn_poly_solid_angle_e(1.0, 0.0, &r) == GN_EDOM,
         "Omega with <r> = 0: GN_EDOM");
  tap_ok(gn_poly_coord_r_e(1.0, 1.0, -0.1, &r) == GN_EDOM,
         "C(r) with cs < 0: GN_EDOM");
  tap_ok(isnan(gn_poly_solid_angle(NAN, 1.0)), "Omega(NaN) is NaN");
}

static void
test_power(void)
{
  char name[160];
  for (size_t i = 0; i < sizeof power_ref / sizeof power_ref[0]; i++) {
    double k = power_ref[i].k, w = power_ref[i].w;
    const double *v = power_ref[i].v;
    gn_poly_dist d;
    int st = gn_poly_power(&d, k, 1.0, w);
    snprintf(name, sizeof name, "power k=%g w=%.13g: constructor", k, w);
    tap_ok(st == GN_OK, "%s", name);
    if (st != GN_OK)
      continue;
    gn_result r;
    for (int n = 1; n <= 5; n++) {
      st = gn_poly_moment_e(&d, n, &r);
      snprintf(name, sizeof name, "power k=%g w=%.13g: <r^%d>", k, w, n);
      /* closed form: a few tens of eps; w = 1e200 takes logarithms */
      check(st, &r, v[n - 1], (w > 1e100 ? 4000 : 100) * EPS, 0, name);
    }
    st = gn_poly_g3_eq8_e(&d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, &r);
    snprintf(name, sizeof name, "power k=%g w=%.13g: g3 Eq. 8 (paper)", k, w);
    check(st, &r, v[5], (w > 1e100 ? 4000 : 500) * EPS, 0, name);
    st = gn_poly_g3_eq8_e(&d, GN_POLY_B2, GN_POLY_C2, &r);
    snprintf(name, sizeof name, "power k=%g w=%.13g: g3 Eq. 8 (exact B2, C2)",
             k, w);
    check(st, &r, v[6], (w > 1e100 ? 4000 : 500) * EPS, 0, name);
    st = gn_poly_g3_e(&d, 1e-10, &r);
    snprintf(name, sizeof name, "power k=%g w=%.13g: g3 exact, tol 1e-10", k,
             w);
    check(st, &r, v[7], 3e-10, 0, name);
    st = gn_poly_g3_e(&d, 1e-13, &r);
    snprintf(name, sizeof name, "power k=%g w=%.13g: g3 exact, tol 1e-13", k,
             w);
    check(st, &r, v[7], 3e-13, 0, name);
    st = gn_poly_coord_e(&d, 1.0, 1e-12, &r);
    snprintf(name, sizeof name, "power k=%g w=%.13g: C/cs", k, w);
    check(st, &r, v[8], 3e-12, 0, name);
  }
}

static void
test_uniform(void)
{
  gn_poly_dist d;
  gn_result r;
  /* Eq. 7: support [2<r>/(w+1), 2w<r>/(w+1)] */
  tap_ok(gn_poly_uniform(&d, 1.5, 3.0) == GN_OK, "Eq. 7 constructor");
  tap_near(d.rmin, 2 * 1.5 / 4.0, 4 * EPS, 0, "Eq. 7: rmin = 2<r>/(w+1)");
  tap_near(d.rmax, 2 * 3.0 * 1.5 / 4.0, 4 * EPS, 0,
           "Eq. 7: rmax = 2w<r>/(w+1)");
  /* scaling: <r^n> ~ <r>^n, g3 and C independent of <r> (ref from the
   * <r> = 1 table) */
  tap_near(gn_poly_moment(&d, 5), pow(1.5, 5) * power_ref[5].v[4], 64 * EPS, 0,
           "<r^5> scales as <r>^5");
  tap_near(gn_poly_g3(&d, 1e-12), power_ref[5].v[7], 1e-12, 0,
           "g3 does not depend on <r>");
  /* monodisperse: g3 = 1 exactly for every method, C = 4 cs (2 + sqrt3) */
  tap_ok(gn_poly_uniform(&d, 2.0, 1.0) == GN_OK, "w = 1 is allowed");
  tap_ok(gn_poly_g3_eq8(&d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER) == 1.0,
         "w = 1: Eq. 8 (paper) gives exactly 1");
  tap_ok(gn_poly_g3_eq8(&d, GN_POLY_B2, GN_POLY_C2) == 1.0,
         "w = 1: Eq. 8 (exact constants) gives exactly 1");
  tap_near(gn_poly_g3(&d, 1e-10), 1.0, 2 * EPS, 0, "w = 1: exact g3 = 1");
  tap_near(gn_poly_coord(&d, 0.75, 1e-10), 0.75 * 4 * (2 + sqrt(3.0)), 8 * EPS,
           0, "w = 1: C = 4 cs (2 + sqrt3)");
  tap_ok(gn_poly_moment(&d, 3) == 8.0, "w = 1: <r^3> = <r>^3 exactly");
  /* w -> 1: no cancellation.  (w^3 - 1)/(3(w - 1)) at w = 1 + 1e-6 is off
   * by ~1e-11 relative; ours must hold 1e-16. */
  tap_ok(gn_poly_uniform(&d, 1.0, 1.0 + 1e-6) == GN_OK, "w = 1 + 1e-6");
  gn_poly_moment_e(&d, 2, &r);
  tap_ok(tap_ulps(r.val, 1.0000000000000833332) <= 2,
         "w = 1 + 1e-6: <r^2> within 2 ulps of mpmath (%.17g)", r.val);
  for (int e = 16; e >= 6; e -= 2) {
    double w = 1.0 + pow(10.0, -e);
    gn_poly_uniform(&d, 1.0, w);
    double g8 = gn_poly_g3_eq8(&d, GN_POLY_B2, GN_POLY_C2);
    double g = gn_poly_g3(&d, 1e-12);
    /* g3 - 1 = 0.269 (w-1)^2 + ... (mpmath row w = 1 + 1e-6) */
    tap_ok(fabs(g8 - 1.0) <= 0.3 * (w - 1) * (w - 1) + 4 * EPS
               && fabs(g - 1.0) <= 0.3 * (w - 1) * (w - 1) + 4 * EPS,
           "w = 1 + 1e-%d: g3 (Eq. 8, exact) -> 1 (%.17g, %.17g)", e, g8, g);
  }
  /* w = infinity: the saturation values */
  tap_ok(gn_poly_uniform(&d, 1.0, INFINITY) == GN_OK, "w = inf is allowed");
  tap_ok(d.rmin == 0.0 && d.rmax == 2.0, "w = inf: f uniform on [0, 2<r>]");
  check(gn_poly_g3_eq8_e(&d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, &r), &r,
        uniform_inf_ref[0], 100 * EPS, 0, "w = inf: Eq. 8 (paper) = 1.62636");
  check(gn_poly_g3_eq8_e(&d, GN_POLY_B2, GN_POLY_C2, &r), &r,
        uniform_inf_ref[1], 100 * EPS, 0, "w = inf: Eq. 8 (exact) = 1.62656");
  check(gn_poly_g3_e(&d, 1e-12, &r), &r, uniform_inf_ref[2], 3e-12, 0,
        "w = inf: exact g3 = 1.63015");
  check(gn_poly_coord_e(&d, 1.0, 1e-12, &r), &r, uniform_inf_ref[3], 3e-12, 0,
        "w = inf: C/cs");
  tap_ok(gn_poly_moment_e(&d, -1, &r) == GN_EDOM && isnan(r.val),
         "w = inf: <1/r> diverges: GN_EDOM");
  /* non-integer and negative moments */
  char name[96];
  for (size_t i = 0; i < sizeof moment_ref / sizeof moment_ref[0]; i++) {
    gn_poly_uniform(&d, 1.0, moment_ref[i][0]);
    snprintf(name, sizeof name, "Eq. 7 w=%.10g: <r^%g>", moment_ref[i][0],
             moment_ref[i][1]);
    check(gn_poly_moment_e(&d, moment_ref[i][1], &r), &r, moment_ref[i][2],
          64 * EPS, 0, name);
  }
}

static void
test_lognormal(void)
{
  char name[96];
  for (size_t i = 0; i < sizeof lognormal_ref / sizeof lognormal_ref[0]; i++) {
    gn_poly_dist d;
    double s = lognormal_ref[i].sigma;
    const double *v = lognormal_ref[i].v;
    tap_ok(gn_poly_lognormal(&d, 1.0, s) == GN_OK, "lognormal sigma=%g", s);
    gn_result r;
    for (int n = 1; n <= 5; n++) {
      snprintf(name, sizeof name, "lognormal sigma=%g: <r^%d>", s, n);
      check(gn_poly_moment_e(&d, n, &r), &r, v[n - 1], 64 * EPS, 0, name);
    }
    snprintf(name, sizeof name, "lognormal sigma=%g: g3 exact (QAGI)", s);
    check(gn_poly_g3_e(&d, 1e-11, &r), &r, v[5], 3e-11, 0, name);
    snprintf(name, sizeof name, "lognormal sigma=%g: C/cs", s);
    check(gn_poly_coord_e(&d, 1.0, 1e-11, &r), &r, v[6], 3e-11, 0, name);
  }
  gn_poly_dist d;
  gn_poly_lognormal(&d, 3.0, 0.0);
  tap_ok(gn_poly_g3(&d, 1e-8) == 1.0, "lognormal sigma = 0: g3 = 1");
}

static void
test_discrete(void)
{
  static const double r2[] = { 1, 2 }, x2[] = { 0.5, 0.5 };
  static const double r3[] = { 0.5, 1, 3 }, x3[] = { 0.2, 0.5, 0.3 };
  static const double r1[] = { 1.0 };
  const double *radii[3] = { r2, r3, r1 }, *fr[3] = { x2, x3, NULL };
  size_t n[3] = { 2, 3, 1 };
  const char *label[3] = { "binary", "ternary", "single" };
  char name[96];
  for (int m = 0; m < 3; m++) {
    gn_poly_dist d;
    gn_result r;
    tap_ok(gn_poly_discrete(&d, n[m], radii[m], fr[m]) == GN_OK, "%s mixture",
           label[m]);
    for (int k = 1; k <= 5; k++) {
      snprintf(name, sizeof name, "%s: <r^%d>", label[m], k);
      check(gn_poly_moment_e(&d, k, &r), &r, discrete_ref[m][k - 1], 64 * EPS,
            0, name);
    }
    snprintf(name, sizeof name, "%s: Eq. 8 (paper)", label[m]);
    check(gn_poly_g3_eq8_e(&d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, &r), &r,
          discrete_ref[m][5], 500 * EPS, 0, name);
    snprintf(name, sizeof name, "%s: Eq. 8 (exact)", label[m]);
    check(gn_poly_g3_eq8_e(&d, GN_POLY_B2, GN_POLY_C2, &r), &r,
          discrete_ref[m][6], 500 * EPS, 0, name);
    snprintf(name, sizeof name, "%s: g3 exact (closed-form sum)", label[m]);
    check(gn_poly_g3_e(&d, 0, &r), &r, discrete_ref[m][7], 200 * EPS, 0, name);
    snprintf(name, sizeof name, "%s: C/cs", label[m]);
    check(gn_poly_coord_e(&d, 1.0, 0, &r), &r, discrete_ref[m][8], 200 * EPS, 0,
          name);
  }
  /* an empirical list is the mixture of its radii with equal weights */
  static const double list[] = { 2, 1, 2, 1, 1, 2 };
  gn_poly_dist e;
  tap_ok(gn_poly_discrete(&e, 6, list, NULL) == GN_OK, "empirical list");
  tap_near(gn_poly_g3(&e, 0), discrete_ref[0][7], 64 * EPS, 0,
           "empirical {1,1,1,2,2,2} = binary 50/50");
  /* weights need not be normalised */
  static const double x2s[] = { 3, 3 };
  gn_poly_discrete(&e, 2, r2, x2s);
  tap_near(gn_poly_moment(&e, 5), discrete_ref[0][4], 16 * EPS, 0,
           "weights {3,3} = {0.5,0.5}");
}

static void
test_errors(void)
{
  gn_poly_dist d = { 0 }, good;
  gn_result r;
  gn_poly_uniform(&good, 1.0, 2.0);
  tap_ok(gn_poly_uniform(&d, 1.0, 0.999) == GN_EDOM, "w < 1: GN_EDOM");
  tap_ok(gn_poly_uniform(&d, 1.0, NAN) == GN_EDOM, "w NaN: GN_EDOM");
  tap_ok(gn_poly_uniform(&d, 0.0, 2.0) == GN_EDOM, "<r> = 0: GN_EDOM");
  tap_ok(gn_poly_uniform(&d, -1.0, 2.0) == GN_EDOM, "<r> < 0: GN_EDOM");
  tap_ok(gn_poly_power(&d, -3.0, 1.0, INFINITY) == GN_EDOM,
         "k = -3, w = inf (not normalisable): GN_EDOM");
  tap_ok(gn_poly_power(&d, NAN, 1.0, 2.0) == GN_EDOM, "k NaN: GN_EDOM");
  tap_ok(gn_poly_lognormal(&d, 1.0, -0.1) == GN_EDOM, "sigma < 0: GN_EDOM");
  tap_ok(gn_poly_uniform(NULL, 1.0, 2.0) == GN_EINVAL, "NULL dist: GN_EINVAL");
  static const double neg[] = { 1.0, -0.5 }, zero[] = { 1.0, 0.0 };
  static const double wneg[] = { 1.0, -1.0 }, w0[] = { 0.0, 0.0 };
  static const double ok2[] = { 1.0, 2.0 }, inf2[] = { 1.0, INFINITY };
  tap_ok(gn_poly_discrete(&d, 2, neg, NULL) == GN_EDOM,
         "negative radius: GN_EDOM");
  tap_ok(gn_poly_discrete(&d, 2, zero, NULL) == GN_EDOM,
         "zero radius: GN_EDOM");
  tap_ok(gn_poly_discrete(&d, 2, inf2, NULL) == GN_EDOM,
         "infinite radius: GN_EDOM");
  tap_ok(gn_poly_discrete(&d, 2, ok2, wneg) == GN_EDOM,
         "negative weight: GN_EDOM");
  tap_ok(gn_poly_discrete(&d, 2, ok2, w0) == GN_EDOM,
         "all weights zero: GN_EDOM");
  tap_ok(gn_poly_discrete(&d, 0, ok2, NULL) == GN_EINVAL,
         "empty list: GN_EINVAL");
  tap_ok(gn_poly_discrete(&d, 2, NULL, NULL) == GN_EINVAL,
         "NULL radii: GN_EINVAL");
  /* a failed constructor leaves *d untouched: still the zeroed struct,
   * which every function rejects with GN_EINVAL and NaN */
  tap_ok(gn_poly_moment_e(&d, 1, &r) == GN_EINVAL && isnan(r.val),
         "moment of an unset dist: GN_EINVAL, NaN");
  tap_ok(gn_poly_g3_e(&d, 1e-8, &r) == GN_EINVAL && isnan(r.val),
         "g3 of an unset dist: GN_EINVAL, NaN");
  tap_ok(isnan(gn_poly_g3_eq8(&d, GN_POLY_B2, GN_POLY_C2)),
         "Eq. 8 of an unset dist: NaN");
  tap_ok(gn_poly_g3_e(&good, 0.0, &r) == GN_EINVAL && isnan(r.val),
         "tol = 0 with quadrature: GN_EINVAL");
  tap_ok(gn_poly_g3_e(&good, 1e-16, &r) == GN_EINVAL,
         "tol below 50 eps: GN_EINVAL");
  tap_ok(gn_poly_coord_e(&good, -1.0, 1e-8, &r) == GN_EDOM,
         "C with cs < 0: GN_EDOM");
  tap_ok(gn_poly_moment_e(&good, NAN, &r) == GN_EDOM, "<r^NaN>: GN_EDOM");
  tap_ok(gn_poly_g3_eq8_e(&good, NAN, 0.2, &r) == GN_EDOM,
         "Eq. 8 with B2 NaN: GN_EDOM");
  gn_poly_uniform(&d, 1.0, 1e10);
  tap_ok(gn_poly_moment_e(&d, 1100, &r) == GN_ERANGE && isnan(r.val),
         "<r^1100> at w = 1e10 overflows: GN_ERANGE");
}

int
main(void)
{
  gsl_set_error_handler_off();
  (void)tap_skip; /* tap.h defines it static; unused here */
  test_constants();
  test_omega();
  test_power();
  test_uniform();
  test_lognormal();
  test_discrete();
  test_errors();
  return tap_done();
}
