// The embedded Runge–Kutta pairs used with error control, as plain data for the one engine.
// Sources: Bogacki & Shampine, Appl. Math. Lett. 2 (1989); Dormand & Prince, J. Comput. Appl.
// Math. 6 (1980) with Shampine's dense output as in Hairer's DOPRI5 code; Tsitouras, Comput.
// Math. Appl. 62 (2011); Hairer's DOP853 code (HNW I, section II.10); Verner's "efficient"
// 7(6) pair from his web page (2010). Decimal values are the nearest doubles of the published
// rationals; the tableau tests check every row, weight and the dense output at theta = 1.
#include <cstddef>
#include <utility>

#include "embedded_tableaux.hpp"

namespace phase::detail {
namespace {

using Row = std::vector<double>;  // coefficients over all stages of a tableau

Row unit(std::size_t n, std::size_t i) {
  Row r(n, 0.0);
  r[i] = 1.0;
  return r;
}

Row combine(double alpha, const Row& x, double beta, const Row& y) {
  Row r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    r[i] = alpha * x[i] + beta * y[i];
  return r;
}

/// Expands Hairer's nested form of a continuous extension,
///   X(theta) = X0 + theta (F0 + (1 - theta) (F1 + theta (F2 + (1 - theta) (F3 + ...)))),
/// where each F_j = h * sum_i F_j[i] k_i, into the polynomial weights b_i(theta) of
/// ButcherTableau::dense (dense[p] multiplies theta^(p+1)).
std::vector<Row> expandNested(const std::vector<Row>& F) {
  const std::size_t n = F.front().size();
  // poly[p] is the stage-coefficient vector multiplying theta^p.
  std::vector<Row> poly;
  for (std::size_t j = F.size(); j-- > 0;) {
    if (poly.empty()) poly.assign(1, Row(n, 0.0));
    for (std::size_t i = 0; i < n; ++i)
      poly[0][i] += F[j][i];
    // Multiply by theta (j even) or by (1 - theta) (j odd).
    std::vector<Row> next(poly.size() + 1, Row(n, 0.0));
    for (std::size_t p = 0; p < poly.size(); ++p) {
      for (std::size_t i = 0; i < n; ++i) {
        if (j % 2 == 0) {
          next[p + 1][i] += poly[p][i];
        } else {
          next[p][i] += poly[p][i];
          next[p + 1][i] -= poly[p][i];
        }
      }
    }
    poly = std::move(next);
  }
  // The outermost factor is theta, so poly[0] is zero: drop it.
  return {poly.begin() + 1, poly.end()};
}

/// b padded with zeros to n entries.
Row padded(const Row& b, std::size_t n) {
  Row r(b);
  r.resize(n, 0.0);
  return r;
}

/// The three terms of the cubic Hermite interpolant in nested form, from the first stage
/// (f at the start) and stage `fNew` (f at the end): F0 = X1 - X0, F1 = h f0 - F0,
/// F2 = 2 F0 - h (f0 + f1).
std::vector<Row> hermiteTerms(const Row& b, std::size_t n, std::size_t fNew) {
  const Row ydiff = padded(b, n);
  const Row f0 = unit(n, 0), f1 = unit(n, fNew);
  Row f2 = combine(2.0, ydiff, -1.0, f0);
  f2 = combine(1.0, f2, -1.0, f1);
  return {ydiff, combine(1.0, f0, -1.0, ydiff), f2};
}

ButcherTableau base(std::string name, int order, int embeddedOrder, Row c, Row a, Row b,
                    Row bEmbedded) {
  ButcherTableau t;
  t.name = std::move(name);
  t.order = order;
  t.embeddedOrder = embeddedOrder;
  t.stages = static_cast<int>(b.size());
  t.c = std::move(c);
  t.a = std::move(a);
  t.b = std::move(b);
  t.bEmbedded = std::move(bEmbedded);
  return t;
}

/// A cubic Hermite dense output for an FSAL method (its last stage is f at the end).
void hermiteFromFsal(ButcherTableau& t) {
  const auto n = static_cast<std::size_t>(t.stages);
  t.dense = expandNested(hermiteTerms(t.b, n, n - 1));
  t.denseOrder = 3;
}

ButcherTableau bs3() {
  ButcherTableau t = base("bs3", 3, 2, {0, 0.5, 0.75, 1},
                          {0, 0, 0, 0,     //
                           0.5, 0, 0, 0,   //
                           0, 0.75, 0, 0,  //
                           2.0 / 9, 1.0 / 3, 4.0 / 9, 0},
                          {2.0 / 9, 1.0 / 3, 4.0 / 9, 0}, {7.0 / 24, 0.25, 1.0 / 3, 0.125});
  t.fsal = true;
  hermiteFromFsal(t);
  return t;
}

ButcherTableau dopri5() {
  const Row b = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
  Row a = {0,
           0,
           0,
           0,
           0,
           0,
           0,  //
           1.0 / 5,
           0,
           0,
           0,
           0,
           0,
           0,
           3.0 / 40,
           9.0 / 40,
           0,
           0,
           0,
           0,
           0,
           44.0 / 45,
           -56.0 / 15,
           32.0 / 9,
           0,
           0,
           0,
           0,
           19372.0 / 6561,
           -25360.0 / 2187,
           64448.0 / 6561,
           -212.0 / 729,
           0,
           0,
           0,
           9017.0 / 3168,
           -355.0 / 33,
           46732.0 / 5247,
           49.0 / 176,
           -5103.0 / 18656,
           0,
           0};
  a.insert(a.end(), b.begin(), b.end());  // the seventh stage is f at the new state (FSAL)
  ButcherTableau t = base(
      "dopri5", 5, 4, {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1}, std::move(a), b,
      {5179.0 / 57600, 0, 7571.0 / 16695, 393.0 / 640, -92097.0 / 339200, 187.0 / 2100, 1.0 / 40});
  t.fsal = true;
  // Shampine's fourth-order continuous extension, in the nested form of Hairer's CONTD5:
  // the Hermite terms plus F3 = h * sum_i d_i k_i.
  auto F = hermiteTerms(t.b, 7, 6);
  F.push_back({-12715105075.0 / 11282082432.0, 0, 87487479700.0 / 32700410799.0,
               -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
               -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0});
  t.dense = expandNested(F);
  t.denseOrder = 4;
  return t;
}

ButcherTableau tsit5() {
  const Row b = {
      0.09646076681806523, 0.01, 0.4798896504144996, 1.379008574103742, -3.290069515436081,
      2.324710524099774,   0};
  Row a = {0,
           0,
           0,
           0,
           0,
           0,
           0,  //
           0.161,
           0,
           0,
           0,
           0,
           0,
           0,
           -0.008480655492356989,
           0.335480655492357,
           0,
           0,
           0,
           0,
           0,
           2.8971530571054935,
           -6.359448489975075,
           4.3622954328695815,
           0,
           0,
           0,
           0,
           5.325864828439257,
           -11.748883564062828,
           7.4955393428898365,
           -0.09249506636175525,
           0,
           0,
           0,
           5.86145544294642,
           -12.92096931784711,
           8.159367898576159,
           -0.071584973281401,
           -0.028269050394068383,
           0,
           0};
  a.insert(a.end(), b.begin(), b.end());
  ButcherTableau t =
      base("tsit5", 5, 4, {0, 0.161, 0.327, 0.9, 0.9800255409045097, 1, 1}, std::move(a), b,
           {0.09468075576583945, 0.009183565540343254, 0.4877705284247616, 1.234297566930479,
            -2.7077123499835256, 1.866628418170587, 1.0 / 66});
  t.fsal = true;
  // Tsitouras' own fourth-order interpolant: b_i(theta) = sum_p r_ip theta^p (p = 1..4).
  const double r[7][4] = {
      {1.0, -2.763706197274826, 2.9132554618219126, -1.0530884977290216},
      {0, 0.13169999999999998, -0.2234, 0.1017},
      {0, 3.9302962368947516, -5.941033872131505, 2.490627285651253},
      {0, -12.411077166933676, 30.33818863028232, -16.548102889244902},
      {0, 37.50931341651104, -88.1789048947664, 47.37952196281928},
      {0, -27.896526289197286, 65.09189467479366, -34.87065786149661},
      {0, 1.5, -4, 2.5},
  };
  t.dense.assign(4, Row(7, 0.0));
  for (std::size_t i = 0; i < 7; ++i) {
    for (std::size_t p = 0; p < 4; ++p)
      t.dense[p][i] = r[i][p];
  }
  t.denseOrder = 4;
  return t;
}

ButcherTableau dop853() {
  constexpr std::size_t s = 13, total = 16;  // 12 stages + the FSAL stage, + 3 dense-only
  Row A(total * total, 0.0);
  auto set = [&A](std::size_t i, std::size_t j, double v) { A[i * total + j] = v; };
  set(1, 0, 5.26001519587677318785587544488e-2);
  set(2, 0, 1.97250569845378994544595329183e-2);
  set(2, 1, 5.91751709536136983633785987549e-2);
  set(3, 0, 2.95875854768068491816892993775e-2);
  set(3, 2, 8.87627564304205475450678981324e-2);
  set(4, 0, 2.41365134159266685502369798665e-1);
  set(4, 2, -8.84549479328286085344864962717e-1);
  set(4, 3, 9.24834003261792003115737966543e-1);
  set(5, 0, 3.7037037037037037037037037037e-2);
  set(5, 3, 1.70828608729473871279604482173e-1);
  set(5, 4, 1.25467687566822425016691814123e-1);
  set(6, 0, 3.7109375e-2);
  set(6, 3, 1.70252211019544039314978060272e-1);
  set(6, 4, 6.02165389804559606850219397283e-2);
  set(6, 5, -1.7578125e-2);
  set(7, 0, 3.70920001185047927108779319836e-2);
  set(7, 3, 1.70383925712239993810214054705e-1);
  set(7, 4, 1.07262030446373284651809199168e-1);
  set(7, 5, -1.53194377486244017527936158236e-2);
  set(7, 6, 8.27378916381402288758473766002e-3);
  set(8, 0, 6.24110958716075717114429577812e-1);
  set(8, 3, -3.36089262944694129406857109825);
  set(8, 4, -8.68219346841726006818189891453e-1);
  set(8, 5, 2.75920996994467083049415600797e1);
  set(8, 6, 2.01540675504778934086186788979e1);
  set(8, 7, -4.34898841810699588477366255144e1);
  set(9, 0, 4.77662536438264365890433908527e-1);
  set(9, 3, -2.48811461997166764192642586468);
  set(9, 4, -5.90290826836842996371446475743e-1);
  set(9, 5, 2.12300514481811942347288949897e1);
  set(9, 6, 1.52792336328824235832596922938e1);
  set(9, 7, -3.32882109689848629194453265587e1);
  set(9, 8, -2.03312017085086261358222928593e-2);
  set(10, 0, -9.3714243008598732571704021658e-1);
  set(10, 3, 5.18637242884406370830023853209);
  set(10, 4, 1.09143734899672957818500254654);
  set(10, 5, -8.14978701074692612513997267357);
  set(10, 6, -1.85200656599969598641566180701e1);
  set(10, 7, 2.27394870993505042818970056734e1);
  set(10, 8, 2.49360555267965238987089396762);
  set(10, 9, -3.0467644718982195003823669022);
  set(11, 0, 2.27331014751653820792359768449);
  set(11, 3, -1.05344954667372501984066689879e1);
  set(11, 4, -2.00087205822486249909675718444);
  set(11, 5, -1.79589318631187989172765950534e1);
  set(11, 6, 2.79488845294199600508499808837e1);
  set(11, 7, -2.85899827713502369474065508674);
  set(11, 8, -8.87285693353062954433549289258);
  set(11, 9, 1.23605671757943030647266201528e1);
  set(11, 10, 6.43392746015763530355970484046e-1);
  // Row 12: the solution weights b; its stage is f at the new state (FSAL).
  set(12, 0, 5.42937341165687622380535766363e-2);
  set(12, 5, 4.45031289275240888144113950566);
  set(12, 6, 1.89151789931450038304281599044);
  set(12, 7, -5.8012039600105847814672114227);
  set(12, 8, 3.1116436695781989440891606237e-1);
  set(12, 9, -1.52160949662516078556178806805e-1);
  set(12, 10, 2.01365400804030348374776537501e-1);
  set(12, 11, 4.47106157277725905176885569043e-2);
  // Rows 13-15: the stages of the seventh-order dense output.
  set(13, 0, 5.61675022830479523392909219681e-2);
  set(13, 6, 2.53500210216624811088794765333e-1);
  set(13, 7, -2.46239037470802489917441475441e-1);
  set(13, 8, -1.24191423263816360469010140626e-1);
  set(13, 9, 1.5329179827876569731206322685e-1);
  set(13, 10, 8.20105229563468988491666602057e-3);
  set(13, 11, 7.56789766054569976138603589584e-3);
  set(13, 12, -8.298e-3);
  set(14, 0, 3.18346481635021405060768473261e-2);
  set(14, 5, 2.83009096723667755288322961402e-2);
  set(14, 6, 5.35419883074385676223797384372e-2);
  set(14, 7, -5.49237485713909884646569340306e-2);
  set(14, 10, -1.08347328697249322858509316994e-4);
  set(14, 11, 3.82571090835658412954920192323e-4);
  set(14, 12, -3.40465008687404560802977114492e-4);
  set(14, 13, 1.41312443674632500278074618366e-1);
  set(15, 0, -4.28896301583791923408573538692e-1);
  set(15, 5, -4.69762141536116384314449447206);
  set(15, 6, 7.68342119606259904184240953878);
  set(15, 7, 4.06898981839711007970213554331);
  set(15, 8, 3.56727187455281109270669543021e-1);
  set(15, 12, -1.39902416515901462129418009734e-3);
  set(15, 13, 2.9475147891527723389556272149);
  set(15, 14, -9.15095847217987001081870187138);
  const Row cAll = {0.0,
                    0.526001519587677318785587544488e-01,
                    0.789002279381515978178381316732e-01,
                    0.118350341907227396726757197510,
                    0.281649658092772603273242802490,
                    0.333333333333333333333333333333,
                    0.25,
                    0.307692307692307692307692307692,
                    0.651282051282051282051282051282,
                    0.6,
                    0.857142857142857142857142857142,
                    1.0,
                    1.0,
                    0.1,
                    0.2,
                    0.777777777777777777777777777778};

  Row a, b(A.begin() + 12 * total, A.begin() + 12 * total + s);
  for (std::size_t i = 0; i < s; ++i)
    a.insert(a.end(), A.begin() + static_cast<std::ptrdiff_t>(i * total),
             A.begin() + static_cast<std::ptrdiff_t>(i * total + s));
  // The fifth-order error weights b - bhat5 as published (E5 in DOP853), and the third-order
  // embedded weights bhat3 (b - E3).
  const Row e5 = {0.1312004499419488073250102996e-1,
                  0,
                  0,
                  0,
                  0,
                  -0.1225156446376204440720569753e1,
                  -0.4957589496572501915214079952,
                  0.1664377182454986536961530415e1,
                  -0.3503288487499736816886487290,
                  0.3341791187130174790297318841,
                  0.8192320648511571246570742613e-1,
                  -0.2235530786388629525884427845e-1,
                  0};
  ButcherTableau t = base("dop853", 8, 5, Row(cAll.begin(), cAll.begin() + s), std::move(a), b,
                          combine(1.0, b, -1.0, e5));
  t.bEmbedded2.assign(s, 0.0);
  t.bEmbedded2[0] = 0.244094488188976377952755905512;
  t.bEmbedded2[8] = 0.733846688281611857341361741547;
  t.bEmbedded2[11] = 0.220588235294117647058823529412e-1;
  t.fsal = true;
  t.extraStages = 3;
  t.cDense.assign(cAll.begin() + s, cAll.end());
  t.aDense.assign(A.begin() + s * total, A.end());

  // Seventh-order dense output (CONTD8): the Hermite terms, then four more, h * D k.
  auto F = hermiteTerms(t.b, total, s - 1);
  const std::vector<std::pair<std::size_t, std::vector<double>>> d = {
      {0,
       {-0.84289382761090128651353491142e1, 0.56671495351937776962531783590,
        -0.30689499459498916912797304727e1, 0.23846676565120698287728149680e1,
        0.21170345824450282767155149946e1, -0.87139158377797299206789907490,
        0.22404374302607882758541771650e1, 0.63157877876946881815570249290,
        -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e2,
        -0.91946323924783554000451984436e1, -0.44360363875948939664310572000e1}},
      {1,
       {0.10427508642579134603413151009e2, 0.24228349177525818288430175319e3,
        0.16520045171727028198505394887e3, -0.37454675472269020279518312152e3,
        -0.22113666853125306036270938578e2, 0.77334326684722638389603898808e1,
        -0.30674084731089398182061213626e2, -0.93321305264302278729567221706e1,
        0.15697238121770843886131091075e2, -0.31139403219565177677282850411e2,
        -0.93529243588444783865713862664e1, 0.35816841486394083752465898540e2}},
      {2,
       {0.19985053242002433820987653617e2, -0.38703730874935176555105901742e3,
        -0.18917813819516756882830838328e3, 0.52780815920542364900561016686e3,
        -0.11573902539959630126141871134e2, 0.68812326946963000169666922661e1,
        -0.10006050966910838403183860980e1, 0.77771377980534432092869265740,
        -0.27782057523535084065932004339e1, -0.60196695231264120758267380846e2,
        0.84320405506677161018159903784e2, 0.11992291136182789328035130030e2}},
      {3,
       {-0.25693933462703749003312586129e2, -0.15418974869023643374053993627e3,
        -0.23152937917604549567536039109e3, 0.35763911791061412378285349910e3,
        0.93405324183624310003907691704e2, -0.37458323136451633156875139351e2,
        0.10409964950896230045147246184e3, 0.29840293426660503123344363579e2,
        -0.43533456590011143754432175058e2, 0.96324553959188282948394950600e2,
        -0.39177261675615439165231486172e2, -0.14972683625798562581422125276e3}},
  };
  // Each D row has nonzeros on stages 0 and 5..15 (in that order).
  for (const auto& [row, values] : d) {
    (void)row;
    Row term(total, 0.0);
    term[0] = values[0];
    for (std::size_t k = 1; k < values.size(); ++k)
      term[4 + k] = values[k];
    F.push_back(term);
  }
  t.dense = expandNested(F);
  t.denseOrder = 7;
  return t;
}

ButcherTableau vern7() {
  const Row b = {0.04715561848627222,
                 0,
                 0,
                 0.25750564298434153,
                 0.26216653977412624,
                 0.15216092656738558,
                 0.4939969170032485,
                 -0.29430311714032503,
                 0.08131747232495111,
                 0};
  Row a = {0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,  //
           0.005,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,  //
           -1.07679012345679,
           1.185679012345679,
           0,
           0,
           0,
           0,
           0,
           0,
           0,
           0,  //
           0.04083333333333333,
           0,
           0.1225,
           0,
           0,
           0,
           0,
           0,
           0,
           0,  //
           0.6389139236255726,
           0,
           -2.455672638223657,
           2.272258714598084,
           0,
           0,
           0,
           0,
           0,
           0,  //
           -2.6615773750187572,
           0,
           10.804513886456137,
           -8.3539146573962,
           0.820487594956657,
           0,
           0,
           0,
           0,
           0,  //
           6.067741434696772,
           0,
           -24.711273635911088,
           20.427517930788895,
           -1.9061579788166472,
           1.006172249242068,
           0,
           0,
           0,
           0,  //
           12.054670076253203,
           0,
           -49.75478495046899,
           41.142888638604674,
           -4.461760149974004,
           2.042334822239175,
           -0.09834843665406107,
           0,
           0,
           0,  //
           10.138146522881808,
           0,
           -42.6411360317175,
           35.76384003992257,
           -4.3480228403929075,
           2.0098622683770357,
           0.3487490460338272,
           -0.27143900510483127,
           0,
           0,  //
           -45.030072034298676,
           0,
           187.3272437654589,
           -154.02882369350186,
           18.56465306347536,
           -7.141809679295079,
           1.3088085781613787,
           0,
           0,
           0};
  ButcherTableau t = base("vern7", 7, 6,
                          {0, 0.005, 0.10888888888888888, 0.16333333333333333, 0.4555,
                           0.6095094489978381, 0.884, 0.925, 1, 1},
                          std::move(a), b,
                          {0.044608606606341174, 0, 0, 0.26716403785713727, 0.22010183001772932,
                           0.2188431703143157, 0.22898717054112028, 0, 0, 0.02029518466335628});
  // Not FSAL. Its own seventh-order interpolant needs six more stages; here the dense output
  // is the cubic Hermite one, whose only extra stage is f at the new state.
  t.extraStages = 1;
  t.cDense = {1};
  t.aDense = padded(b, 11);
  t.dense = expandNested(hermiteTerms(b, 11, 10));
  t.denseOrder = 3;
  return t;
}

}  // namespace

void appendEmbeddedTableaux(std::vector<ButcherTableau>& all) {
  all.push_back(bs3());
  all.push_back(dopri5());
  all.push_back(tsit5());
  all.push_back(dop853());
  all.push_back(vern7());
}

}  // namespace phase::detail
