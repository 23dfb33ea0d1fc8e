// The mixed-model script against R itself (Rscript with lme4, Debian's r-cran-lme4: the test fails, naming
// it, where R is missing; it is never skipped): R reads every string literal back as the same bytes, and
// lme4's estimates equal what balanced designs give in closed form.
#include "recordings/analysis/mixed_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "recordings/scenario/config_error.hpp"

namespace fs = std::filesystem;
using namespace pav::recordings;

namespace {

fs::path workDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pav_mixed_model_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs Rscript on a script file; its output beside it. The exit status.
int rscript(const fs::path& script) {
  const std::string cmd = "Rscript '" + script.string() + "' > '" + script.string() + ".out' 2>&1";
  return std::system(cmd.c_str());
}

// One participant-condition-replicate value of a long CSV (the columns analyze --long writes).
struct Obs {
  std::string participant, condition;
  int position;
  double value;
};

const std::string kLongHeader =
    "session,participant,condition,assist,assist_mode,haptics,task,seed,position,metric,value,unit\n";

// The rows of one metric (no header).
std::string longRows(const std::string& metric, const std::vector<Obs>& obs) {
  std::string out;
  for (const auto& o : obs) {
    char v[64];
    std::snprintf(v, sizeof v, "%.17g", o.value);
    out += "s," + o.participant + "," + o.condition + ",1,paper,none,t,1," + std::to_string(o.position) +
           "," + metric + "," + v + ",m\n";
  }
  return out;
}

}  // namespace

TEST_CASE("rStringLiteral: R reads every literal back as the same bytes (random bytes, quotes, code)",
          "[functional]") {
  const fs::path dir = workDir("literal");
  std::mt19937 rng(7);
  std::vector<std::string> cases = {"",
                                    "plain",
                                    "a\"b",
                                    "back\\slash",
                                    "\"); system(\"touch PWNED\"); (\"",
                                    "new\nline\r\ttab",
                                    "$(touch X)`id`",
                                    "caf\xc3\xa9",
                                    "\xff\xfe\x01\x7f"};
  for (int i = 0; i < 200; ++i) {
    std::string s(static_cast<std::size_t>(rng() % 40), ' ');
    for (auto& c : s) c = static_cast<char>(1 + rng() % 255);  // every byte but NUL
    cases.push_back(s);
  }
  std::string script;
  for (std::size_t i = 0; i < cases.size(); ++i)
    script += "writeBin(charToRaw(" + rStringLiteral(cases[i]) + "), " +
              rStringLiteral((dir / (std::to_string(i) + ".bin")).string()) + ")\n";
  writeFile(dir / "literal.R", script);
  REQUIRE(rscript(dir / "literal.R") == 0);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO("case " << i);
    CHECK(readFile(dir / (std::to_string(i) + ".bin")) == cases[i]);
  }
  CHECK_FALSE(fs::exists(dir / "PWNED"));
  CHECK_FALSE(fs::exists("PWNED"));
  CHECK_THROWS_AS(rStringLiteral(std::string("a\0b", 3)), std::invalid_argument);
}

TEST_CASE(
    "mixedModelScript: lme4's condition effects equal the differences of condition means (balanced design)",
    "[functional]") {
  // Balanced and complete (every participant once in every condition): the maximum-likelihood fixed effects
  // of value ~ condition + (1 | participant) are the differences of the condition means, whatever the
  // variances.
  const fs::path dir = workDir("balanced");
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  const std::vector<std::string> conditions = {"paper", "off", "improved, force"};  // a comma: quoted in CSV
  const std::map<std::string, double> effect = {{"paper", 0.0}, {"off", -1.5}, {"improved, force", 0.4}};
  std::vector<Obs> obs;
  std::map<std::string, double> sum;
  const int participants = 9;
  for (int p = 0; p < participants; ++p) {
    const double intercept = 2.0 * unit(rng);
    for (std::size_t c = 0; c < conditions.size(); ++c) {
      const double v = 10.0 + intercept + effect.at(conditions[c]) + 0.5 * unit(rng);
      obs.push_back({"P" + std::to_string(p), conditions[c], 0, v});
      sum[conditions[c]] += v;
    }
  }
  std::string csv = kLongHeader + longRows("min_separation", obs);
  // (the condition with a comma must be quoted in the CSV)
  for (std::size_t at = 0; (at = csv.find(",improved, force,", at)) != std::string::npos; at += 19)
    csv.replace(at, 17, ",\"improved, force\",");
  writeFile(dir / "long.csv", csv);
  MixedModelSpec spec{
      (dir / "long.csv").string(), (dir / "model.csv").string(), conditions, {"min_separation"}};
  writeFile(dir / "model.R", mixedModelScript(spec));
  REQUIRE(rscript(dir / "model.R") == 0);
  const auto rows = readMixedModelCsv(spec.result_csv);
  std::map<std::string, MixedModelRow> by_term;
  for (const auto& r : rows) by_term[r.term] = r;
  REQUIRE(by_term.count("conditionoff") == 1);
  REQUIRE(by_term.count("conditionimproved, force") == 1);
  const double mean_paper = sum["paper"] / participants;
  for (const std::string c : {"off", "improved, force"}) {
    const auto& r = by_term.at("condition" + c);
    INFO(c);
    CHECK(*r.estimate == Approx(sum[c] / participants - mean_paper).margin(1e-8));
    CHECK(*r.ci_low < *r.estimate);
    CHECK(*r.ci_high > *r.estimate);
    CHECK(*r.se > 0.0);
    CHECK(r.n_obs == 27);
    CHECK(r.n_participants == participants);
    CHECK(r.random == "intercept");  // one session per participant and condition: no slope
    CHECK(*r.lrt_df == 2.0);
    CHECK(*r.lrt_p < 1e-6);
  }
}

TEST_CASE("mixedModelScript: a random condition slope where each participant has replicates",
          "[functional]") {
  const fs::path dir = workDir("slopes");
  std::mt19937 rng(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Obs> obs;
  for (int p = 0; p < 12; ++p) {
    const double intercept = unit(rng), slope = 1.0 + 0.8 * unit(rng);  // participants differ in the effect
    for (int rep = 0; rep < 3; ++rep) {
      obs.push_back({"P" + std::to_string(p), "a", 2 * rep, 5.0 + intercept + 0.2 * unit(rng)});
      obs.push_back({"P" + std::to_string(p), "b", 2 * rep + 1, 5.0 + intercept + slope + 0.2 * unit(rng)});
    }
  }
  writeFile(dir / "long.csv",
            kLongHeader + longRows("m", obs) + longRows("flat", {{"P1", "a", 0, 1.0}, {"P2", "b", 1, 1.0}}));
  MixedModelSpec spec{(dir / "long.csv").string(), (dir / "model.csv").string(), {"a", "b"}, {"m", "flat"}};
  writeFile(dir / "model.R", mixedModelScript(spec));
  REQUIRE(rscript(dir / "model.R") == 0);
  const auto rows = readMixedModelCsv(spec.result_csv);
  bool slope = false, position = false, flat = false;
  for (const auto& r : rows) {
    if (r.metric == "m" && r.term == "conditionb") {
      slope = r.random == "intercept+slope";
      CHECK(*r.ci_low < 1.0);  // the mean slope, 1 (a 95 % interval: the seed is fixed)
      CHECK(*r.ci_high > 1.0);
    }
    position = position || (r.metric == "m" && r.term == "position");
    if (r.metric == "flat") {
      flat = true;
      CHECK(r.term.empty());
      CHECK(r.random.empty());
      CHECK_FALSE(r.note.empty());
    }
  }
  CHECK(slope);
  CHECK(position);  // the order position varies: a term of its own
  CHECK(flat);      // a metric without variance: a row that says why it was not fitted
}

TEST_CASE("readMixedModelCsv: a malformed result names the file, the line and the field", "[unit]") {
  const fs::path dir = workDir("bad");
  const std::string header =
      "\"metric\",\"term\",\"estimate\",\"se\",\"ci_low\",\"ci_high\",\"lrt_chisq\",\"lrt_df\",\"lrt_p\","
      "\"n_obs\",\"n_participants\",\"random\",\"singular\",\"note\"\n";
  writeFile(dir / "ok.csv",
            header + "\"m\",\"conditionb\",1.5,0.2,1.1,1.9,4,1,0.04,10,5,\"intercept\",FALSE,\"\"\n");
  const auto rows = readMixedModelCsv((dir / "ok.csv").string());
  REQUIRE(rows.size() == 1);
  CHECK(*rows[0].estimate == 1.5);
  CHECK(rows[0].n_participants == 5);
  writeFile(dir / "nan.csv", header + "\"m\",\"t\",abc,0.2,1.1,1.9,4,1,0.04,10,5,\"intercept\",FALSE,\"\"\n");
  CHECK_THROWS_WITH(readMixedModelCsv((dir / "nan.csv").string()),
                    Catch::Contains("nan.csv") && Catch::Contains("line 2 estimate = abc"));
  writeFile(dir / "short.csv", header + "\"m\",\"t\"\n");
  CHECK_THROWS_WITH(readMixedModelCsv((dir / "short.csv").string()), Catch::Contains("line 2"));
  writeFile(dir / "other.csv", "a,b\n1,2\n");
  CHECK_THROWS_AS(readMixedModelCsv((dir / "other.csv").string()), ConfigError);
  CHECK_THROWS_AS(readMixedModelCsv((dir / "absent.csv").string()), ConfigError);
}

TEST_CASE("csvRecords: quoted commas, doubled quotes and line breaks inside fields, CRLF between records",
          "[unit]") {
  const auto r = csvRecords("a,\"b,c\",\"say \"\"hi\"\"\"\r\n\"two\nlines\",,x\n");
  REQUIRE(r.size() == 2);
  CHECK(r[0] == std::vector<std::string>{"a", "b,c", "say \"hi\""});
  CHECK(r[1] == std::vector<std::string>{"two\nlines", "", "x"});
  CHECK_THROWS_AS(csvRecords("\"open"), std::invalid_argument);
}
