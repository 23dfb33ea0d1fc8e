// The statistics of analyze's within-subject comparison (recordings/analysis/analysis.hpp, docs/studies.md)
// against published outputs of R: t.test(paired = TRUE) on Student's sleep data, p.adjust(method = "holm"),
// poisson.test's exact interval; the contrasts, the condition order, the factor columns and the sensitivity
// check on hand-built sessions with known answers.
#include "recordings/analysis/analysis.hpp"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

using namespace pav::recordings;

namespace {

// Student (1908), R's `sleep`: extra hours of sleep of 10 patients with drug 1 and with drug 2.
constexpr double kDrug1[] = {0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
constexpr double kDrug2[] = {1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};

AnalyzedSession session(const std::string& participant, const std::string& condition, double separation,
                        int collisions = 0) {
  AnalyzedSession a;
  a.path = participant + "-" + condition + ".json";
  a.participant = participant;
  a.condition = condition;
  a.status = "completed";
  a.metrics.min_separation_m = separation;
  a.metrics.collisions = collisions;
  a.task = "street";
  a.seed = 1;
  return a;
}

std::vector<AnalyzedSession> sleepSessions() {
  std::vector<AnalyzedSession> s;
  for (int i = 0; i < 10; ++i) {
    s.push_back(session("P" + std::to_string(i), "drug1", kDrug1[i]));
    s.push_back(session("P" + std::to_string(i), "drug2", kDrug2[i]));
  }
  return s;
}

const PairedComparison& find(const std::vector<PairedComparison>& p, const std::string& metric,
                             const std::string& b, const std::string& a) {
  for (const auto& r : p)
    if (r.metric == metric && r.condition_a == a && r.condition_b == b) return r;
  FAIL("no comparison " << metric << " " << b << " - " << a);
  return p.front();
}

}  // namespace

TEST_CASE("paired comparison: R's t.test(extra ~ group, data = sleep, paired = TRUE)", "[unit]") {
  // R 4.x: t = -4.0621, df = 9, p-value = 0.002833, 95 % CI -2.4598858 -0.7001142, mean difference -1.58
  // (group 1 minus group 2; here B - A = drug2 - drug1, the sign reversed); sd of the differences 1.229995.
  const auto paired = withinSubject(sleepSessions());
  const auto& r = find(paired, "min_separation", "drug2", "drug1");
  CHECK(r.n == 10);
  CHECK(*r.mean_diff == Approx(1.58).margin(1e-12));
  CHECK(*r.ci_low == Approx(0.7001142).margin(1e-7));
  CHECK(*r.ci_high == Approx(2.4598858).margin(1e-7));
  CHECK(*r.t == Approx(4.0621).margin(1e-4));
  CHECK(*r.df == 9.0);
  CHECK(*r.p == Approx(0.002833).margin(1e-6));
  CHECK(*r.sd_diff == Approx(1.229995).margin(1e-6));
  CHECK(*r.d_z == Approx(1.58 / 1.229995).margin(1e-5));
  CHECK(*r.p_holm == Approx(*r.p));  // one contrast: Holm changes nothing
  // A metric equal in both conditions for everybody: no spread, so t, p and d_z are undefined, not 0 or inf.
  const auto& c = find(paired, "collisions", "drug2", "drug1");
  CHECK(*c.mean_diff == 0.0);
  CHECK(!c.t);
  CHECK(!c.p);
  CHECK(!c.d_z);
}

TEST_CASE("Student's t: the CDF and quantile against R's pt and qt", "[unit]") {
  CHECK(studentTCdf(2.262157, 9) == Approx(0.975).margin(1e-6));  // qt(0.975, 9) = 2.262157
  CHECK(studentTCdf(-1.0, 1) == Approx(0.25).margin(1e-12));      // Cauchy
  CHECK(studentTQuantile(0.975, 4) == Approx(2.776445).margin(1e-6));
}

TEST_CASE("Holm's adjustment is R's p.adjust(p, \"holm\")", "[unit]") {
  // p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02
  const auto a = holmAdjust({0.01, 0.04, 0.03, 0.005});
  CHECK(*a[0] == Approx(0.03));
  CHECK(*a[1] == Approx(0.06));
  CHECK(*a[2] == Approx(0.06));
  CHECK(*a[3] == Approx(0.02));
  // Undefined p-values are not in the family: the others are adjusted as if they were alone.
  const auto b = holmAdjust({0.02, std::nullopt, 0.6});
  CHECK(*b[0] == Approx(0.04));
  CHECK(!b[1]);
  CHECK(*b[2] == Approx(0.6));
  CHECK(*holmAdjust({0.7, 0.9})[0] == 1.0);  // capped at 1
}

TEST_CASE("the exact Poisson interval of a mean count is R's poisson.test", "[unit]") {
  // poisson.test(5)$conf.int: 1.623486 11.668332; poisson.test(0): 0 3.688879; poisson.test(10, 4): 1.198847
  // 4.597589 (events per unit: the mean count of 4 sessions).
  auto [lo, hi] = poissonMeanCi95(5, 1);
  CHECK(lo == Approx(1.623486).margin(1e-6));
  CHECK(hi == Approx(11.668332).margin(1e-6));
  std::tie(lo, hi) = poissonMeanCi95(0, 1);
  CHECK(lo == 0.0);
  CHECK(hi == Approx(3.688879).margin(1e-6));
  std::tie(lo, hi) = poissonMeanCi95(10, 4);
  CHECK(lo == Approx(1.198847).margin(1e-6));
  CHECK(hi == Approx(4.597589).margin(1e-6));
}

TEST_CASE("contrasts: against a reference, all pairs or named, in the experiment's order", "[unit]") {
  std::vector<AnalyzedSession> s;
  for (int p = 0; p < 3; ++p)
    for (const char* c : {"zeta", "alpha", "mid-dle"})
      s.push_back(session("P" + std::to_string(p), c, p + (c[0] == 'a' ? 1.0 : c[0] == 'm' ? 2.5 : 0.0)));
  // Without an order: first appearance (not the alphabet's).
  CHECK(conditionOrder(s) == std::vector<std::string>{"zeta", "alpha", "mid-dle"});
  const std::vector<std::string> order = {"alpha", "mid-dle", "zeta"};
  CHECK(conditionOrder(s, order) == order);
  const auto stats = byCondition(s, order);
  REQUIRE(stats.size() == 3);
  CHECK(stats[0].condition == "alpha");
  const auto count = [](const std::vector<PairedComparison>& p) {
    std::size_t n = 0;
    for (const auto& r : p) n += r.metric == "min_separation";
    return n;
  };
  const auto ref = withinSubject(s, order);
  CHECK(count(ref) == 2);
  CHECK(ref.front().condition_a == "alpha");
  CHECK(find(ref, "min_separation", "zeta", "alpha").mean_diff == Approx(-1.0));
  ContrastSpec all;
  all.mode = "all";
  CHECK(count(withinSubject(s, order, all)) == 3);
  ContrastSpec named;
  named.named.push_back(parseContrast("mid-dle-zeta", order));  // names with '-': split where both are names
  const auto n = withinSubject(s, order, named);
  REQUIRE(count(n) == 1);
  CHECK(find(n, "min_separation", "mid-dle", "zeta").mean_diff == Approx(2.5));
  CHECK_THROWS_AS(parseContrast("alpha-nothing", order), std::invalid_argument);
  ContrastSpec bad;
  bad.reference = "nothing";
  CHECK_THROWS_AS(withinSubject(s, order, bad), std::invalid_argument);
}

TEST_CASE("the factors are columns of --long and --csv", "[unit]") {
  auto a = session("P01", "improved-force", 1.5);
  a.assist_mode = "improved";
  a.haptics = "force";
  a.seed = 12;
  a.position = 3;
  a.cues = pav::haptics::CueStats{};
  a.cues->mean_abs = {0.1, 0.2, 0.3};
  a.cues->sign_reversals_total = 4;
  const std::vector<AnalyzedSession> s = {a};
  const std::string longcsv = analysisLongCsv(s);
  CHECK(longcsv.rfind(
            "session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit\n",
            0) == 0);
  CHECK_THAT(longcsv,
             Catch::Contains("P01-improved-force.json,P01,improved-force,1,improved,force,street,12,3,"
                             "min_separation,1.5,m\n") &&
                 Catch::Contains(",cue_mean_abs_pitch,0.2,full scale\n") &&
                 Catch::Contains(",cue_sign_reversals,4,count\n"));
  const std::string csv = analysisSessionsCsv(s);
  CHECK(
      csv.rfind("kind,session,participant,condition,status,n,assist,assist_mode,haptics,task,seed,position,",
                0) == 0);
  CHECK_THAT(csv, Catch::Contains(",cue_mean_abs_roll,"));
}

TEST_CASE("the sensitivity check names metrics the conditions cannot change", "[unit]") {
  std::vector<AnalyzedSession> s;
  for (int p = 0; p < 4; ++p)
    for (const char* c : {"off", "on"}) {
      // min_separation differs between participants but not conditions; collisions are 0 throughout.
      auto a = session("P" + std::to_string(p), c, 1.0 + p);
      a.metrics.stick_reversal_rate_hz = std::string(c) == "on" ? p + 0.5 : p;  // a real condition effect
      s.push_back(a);
    }
  const auto w = sensitivityCheck(s);
  const auto kind = [&](const std::string& m) {
    for (const auto& x : w)
      if (x.metric == m) return x.kind;
    return std::string();
  };
  CHECK(kind("collisions") == "constant");
  CHECK(kind("min_separation") == "no condition effect");
  CHECK(kind("stick_reversal_rate").empty());
  CHECK_THAT(sensitivityText(w), Catch::Contains("warning: sensitivity: collisions: constant"));
  // One participant of four with a difference: most participants show none.
  s[1].metrics.min_separation_m = 9.0;
  const auto w2 = sensitivityCheck(s);
  bool most = false;
  for (const auto& x : w2)
    most = most || (x.metric == "min_separation" && x.kind == "no condition effect for most participants");
  CHECK(most);
}
