// pavtrainer report: the decimation, the t quantile, the SVG charts' series, the pages of recorded fixtures,
// and bad input (exit 2, nothing written). The page in a browser: report_browser_test.py.
#include "trainer/report/report.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "recordings/analysis/analysis.hpp"
#include "recordings/json/json_flat.hpp"
#include "recordings/scenario/config_error.hpp"
#include "recordings/session/session.hpp"
#include "trainer/report/svg.hpp"

namespace {

namespace fs = std::filesystem;
using pav::report::MinMaxDecimator;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::string fixture(const std::string& name) {
  return std::string(PAV_SOURCE_DIR) + "/tests/fixtures/sessions/" + name;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pav_report." + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string fixtureText(const std::string& name) {
  std::stringstream s;
  s << std::ifstream(fixture(name), std::ios::binary).rdbuf();
  return s.str();
}

// text as the session file s.json of a scratch folder.
std::string scratchSession(const std::string& folder, const std::string& text) {
  const fs::path p = scratch(folder) / "s.json";
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

int runExe(const std::string& args, std::string* err = nullptr) {
  const fs::path e = scratch("stderr") / "err.txt";
  const int rc =
      std::system((std::string(PAV_TRAINER_EXE) + " " + args + " >/dev/null 2>" + e.string()).c_str());
  if (err) {
    std::stringstream s;
    s << std::ifstream(e).rdbuf();
    *err = s.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A chart of type Chart with its id, title and axis labels set.
template <class Chart>
Chart labelled(const std::string& id, const std::string& title, const std::string& x_label,
               const std::string& y_label) {
  Chart c;
  c.id = id;
  c.title = title;
  c.x_label = x_label;
  c.y_label = y_label;
  return c;
}

}  // namespace

TEST_CASE("min/max decimation keeps a one-frame spike and at most two values a bucket", "[unit]") {
  MinMaxDecimator d(100);
  const std::size_t n = 100000;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.005 * static_cast<double>(i);
    d.add(t, i == 54321 ? 1e3 : std::sin(t));
  }
  d.finish();
  REQUIRE(d.t().size() == d.y().size());
  CHECK(d.y().size() <= 2 * n / 100);
  CHECK(*std::max_element(d.y().begin(), d.y().end()) == 1e3);
  CHECK(std::is_sorted(d.t().begin(), d.t().end()));
  // The envelope of sin is kept: its extremes are within the bucket's sampling of +-1.
  CHECK(*std::min_element(d.y().begin(), d.y().end()) == Approx(-1.0).margin(1e-3));
}

TEST_CASE("min/max decimation with a bucket of one frame keeps every value, NaN buckets break the line",
          "[unit]") {
  MinMaxDecimator one(1);
  for (int i = 0; i < 5; ++i) one.add(i, i * i);
  one.finish();
  CHECK(one.y() == std::vector<double>{0, 1, 4, 9, 16});
  MinMaxDecimator gap(2);
  gap.add(0, 1), gap.add(1, 2), gap.add(2, std::nan("")), gap.add(3, std::nan("")), gap.add(4, 5);
  gap.finish();
  REQUIRE(gap.y().size() == 4);
  CHECK(std::isnan(gap.y()[2]));
  CHECK(gap.y()[3] == 5);
  CHECK(pav::report::framesPerBucket(720001, 600) == 1201);
  CHECK(pav::report::framesPerBucket(10, 600) == 1);
}

TEST_CASE("Student's t 0.975 quantile against published tables", "[unit]") {
  // NIST/SEMATECH e-Handbook, table of upper critical values of the t distribution (alpha = 0.025).
  CHECK(pav::recordings::studentT975(1) == Approx(12.706).margin(1e-3));
  CHECK(pav::recordings::studentT975(10) == Approx(2.228).margin(1e-3));
  CHECK(pav::recordings::studentT975(40) == Approx(2.021).margin(1e-3));
  CHECK(pav::recordings::studentT975(60) == Approx(2.000).margin(1e-3));
  CHECK(pav::recordings::studentT975(100) == Approx(1.984).margin(1e-3));
  CHECK(pav::recordings::studentT975(100000) == Approx(1.960).margin(1e-3));
}

TEST_CASE("a line chart has one data-series element per series, a title, axes and a legend", "[unit]") {
  auto c = labelled<pav::report::LineChart>("x", "forces <eq 13>", "t [s]", "F [field units]");
  c.series = {{"a", {0, 1, 2}, {0, 1, 0}, {255, 0, 0}, false},
              {"b", {0, 1, 2}, {1, std::nan(""), 1}, {0, 0, 255}, true}};
  c.guides = {{0.5, "cap"}};
  const auto svg = pav::report::lineChartSvg(c, 800, 200);
  CHECK(count(svg, "data-series=") == 2);
  CHECK(count(svg, "class=\"title\"") == 1);
  CHECK(svg.find("forces &lt;eq 13&gt;") != std::string::npos);  // escaped
  CHECK(svg.find("t [s]") != std::string::npos);
  CHECK(svg.find("F [field units]") != std::string::npos);
  CHECK(svg.find(">cap<") != std::string::npos);  // the guide's legend entry
  // The NaN breaks series b into two pieces: two M commands.
  const auto b = svg.find("data-series=\"b\"");
  const auto d_end = svg.find("\"", svg.find("d=\"", b) + 3);
  CHECK(count(svg.substr(b, d_end - b), "M") == 2);
}

TEST_CASE("an error bar chart draws a point and a bar per condition", "[unit]") {
  auto c = labelled<pav::report::ErrorBarChart>("m", "min_separation", "condition", "min_separation [m]");
  c.categories = {"A", "B", "C"};
  c.series = {{"mean", {0, 0, 0}, {{"A", 1, 0.5, 1.5, "n = 3"}, {"B", 2, 2, 2, "n = 1"}}}};
  const auto svg = pav::report::errorBarChartSvg(c, 500, 260);
  CHECK(count(svg, "data-series=") == 1);
  CHECK(count(svg, "class=\"point\"") == 2);
  CHECK(count(svg, "<line x1") >= 3);  // A's bar and its two caps (B has no interval)
}

TEST_CASE("an error bar chart's category labels are whole: wrapped, never cut", "[unit]") {
  for (const std::string label : {"improved-force", "paper_force_gain-0.8", "averyveryverylongname", "a b"}) {
    const auto lines = pav::report::wrapLabel(label, 6);
    std::string joined;
    for (const auto& l : lines) {
      CHECK(l.size() <= 6);
      joined += l;
    }
    CHECK(joined == label);  // every character, in order
  }
  CHECK(pav::report::wrapLabel("improved-force", 9) == std::vector<std::string>{"improved-", "force"});
  auto c = labelled<pav::report::ErrorBarChart>("m", "t", "condition", "y");
  c.categories = {"assist-off", "paper", "paper-force", "improved", "improved-force"};
  c.series = {{"mean", {0, 0, 0}, {{"improved-force", 1, 0.5, 1.5, "n = 3"}}}};
  const auto svg = pav::report::errorBarChartSvg(c, 300, 260);
  CHECK(svg.find("\u2026") == std::string::npos);  // no ellipsis
  CHECK(svg.find(">force</tspan>") != std::string::npos);
}

TEST_CASE("flattenJson lists every leaf with its path", "[unit]") {
  const auto l = pav::recordings::flattenJson(
      R"({"lesson": {"passed": true, "criteria": [{"name": "x"}], "e": {}}})", "test");
  REQUIRE(l.size() == 3);
  CHECK(l[0].path == "lesson.passed");
  CHECK(l[0].value == "true");
  CHECK(l[1].path == "lesson.criteria[0].name");
  CHECK(l[1].string);
  CHECK(l[2].value == "{}");
  CHECK_THROWS_AS(pav::recordings::flattenJson("{\"a\": 1, \"a\": 2}", "test"), pav::recordings::ConfigError);
}

TEST_CASE("the page of a recorded session holds every chart and the metrics", "[functional]") {
  const auto html = pav::report::sessionReportHtml(fixture("headon-points-3.5s.json"));
  for (const char* id :
       {"map-top", "map-side", "flight-force", "flight-attitude", "flight-thrust", "flight-distance",
        "flight-lateral", "flight-forward", "commands-roll", "commands-pitch", "commands-thrust"}) {
    INFO(id);
    CHECK(count(html, std::string("data-chart=\"") + id + "\"") == 1);
  }
  CHECK(html.find("min_separation") != std::string::npos);
  CHECK(html.find("<script") == std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);
  CHECK(html.find("href=\"http") == std::string::npos);
}

TEST_CASE("a long session's page stays small: the series are decimated", "[functional]") {
  // The fixture at its own length, and the same page with buckets of 10x fewer frames: the page of a session
  // 10x as long has the size of the second (the bucket count, not the frame count, sets it).
  const auto full = pav::report::sessionReportHtml(fixture("headon-points-3.5s.json"), {10000, 10000, 200});
  const auto cut = pav::report::sessionReportHtml(fixture("headon-points-3.5s.json"), {60, 200, 200});
  CHECK(cut.size() < full.size() / 2);
}

TEST_CASE("report: bad input is exit 2 with nothing written", "[functional]") {
  const auto d = scratch("bad");
  std::ofstream(d / "notes.json") << R"({"format": "something else"})";
  std::ofstream(d / "file.txt") << "x";
  std::string err;
  // Not a session.
  CHECK(runExe("report " + (d / "notes.json").string() + " --out " + (d / "out1").string(), &err) == 2);
  CHECK(err.find("notes.json") != std::string::npos);
  CHECK(!fs::exists(d / "out1"));
  // A missing input.
  CHECK(runExe("report " + (d / "missing.json").string() + " --out " + (d / "out2").string(), &err) == 2);
  CHECK(err.find("missing.json") != std::string::npos);
  CHECK(!fs::exists(d / "out2"));
  // --out is a file, or the input folder.
  CHECK(runExe("report " + fixture("headon-points-3.5s.json") + " --out " + (d / "file.txt").string(),
               &err) == 2);
  CHECK(err.find("--out") != std::string::npos);
  CHECK(runExe("report " + d.string() + " --out " + d.string(), &err) == 2);
  CHECK(err.find("input folder") != std::string::npos);
  // A folder with neither sessions nor safety outputs.
  CHECK(runExe("report " + d.string() + " --out " + (d / "out3").string(), &err) == 2);
  CHECK(!fs::exists(d / "out3"));
  // A truncated session in a folder: named, nothing written.
  const auto batch = scratch("bad-batch");
  fs::copy_file(fixture("headon-points-3.5s.json"), batch / "a.json");
  std::stringstream text;
  text << std::ifstream(fixture("headon-points-3.5s.json")).rdbuf();
  std::ofstream(batch / "b.json") << text.str().substr(0, text.str().size() / 2);
  CHECK(runExe("report " + batch.string() + " --out " + (d / "out4").string(), &err) == 2);
  CHECK(err.find("b.json") != std::string::npos);
  CHECK(!fs::exists(d / "out4"));
  // And the good folder writes its page.
  fs::remove(batch / "b.json");
  CHECK(runExe("report " + batch.string() + " --out " + (d / "out5").string(), &err) == 0);
  CHECK(fs::is_regular_file(d / "out5" / "index.html"));
  // A JSON that only mentions the format's name (not as its "format") is another file, not a bad session.
  std::ofstream(batch / "notes.json") << R"({"note": "these are \"pavtrainer-session\" files", "n": 1})";
  CHECK(runExe("report " + batch.string() + " --out " + (d / "out6").string(), &err) == 0);
  std::stringstream page;
  page << std::ifstream(d / "out6" / "index.html").rdbuf();
  CHECK(page.str().find("1 sessions") != std::string::npos);
  CHECK(page.str().find("1 other files") != std::string::npos);
}

TEST_CASE("a summary's lesson object is shown field by field, without one there is no lesson section",
          "[functional]") {
  std::string s = fixtureText("headon-points-3.5s.json");
  const auto at = s.find("\"summary\": {");
  REQUIRE(at != std::string::npos);
  s.insert(
      at + 12,
      R"("lesson": {"name": "stop-short", "passed": false, "criteria": [{"metric": "min_separation", "value": 0.8}]},)");
  const auto html = pav::report::sessionReportHtml(scratchSession("lesson", s));
  CHECK(html.find("id=\"lesson\"") != std::string::npos);
  CHECK(html.find("criteria[0].metric") != std::string::npos);
  CHECK(html.find("stop-short") != std::string::npos);
  CHECK(pav::report::sessionReportHtml(fixture("headon-points-3.5s.json")).find("id=\"lesson\"") ==
        std::string::npos);
}

TEST_CASE("esc: control characters made visible, bad UTF-8 replaced, bidi controls closed and isolated",
          "[unit]") {
  using pav::report::esc;
  CHECK(esc("a<b>&\"'") == "a&lt;b&gt;&amp;&quot;&#39;");
  CHECK(esc(std::string("n\0ul", 4)) == "n\u2400ul");
  CHECK(esc("bel\x07 esc\x1b del\x7f") == "bel\u2407 esc\u241b del\u2421");
  CHECK(esc("tab\tline\n") == "tab\tline\n");
  CHECK(esc("caf\xe9!") == "caf\ufffd!");                    // Latin-1, not UTF-8
  CHECK(esc("\xc2\x85") == "\ufffd");                        // C1 NEL
  CHECK(esc("\xe2\x82") == "\ufffd\ufffd");                  // truncated
  CHECK(esc("\xc0\xaf") == "\ufffd\ufffd");                  // overlong '/'
  CHECK(esc("caf\xc3\xa9 \xd7\xa9") == "caf\u00e9 \u05e9");  // valid UTF-8 is kept
  // U+202E (RLO) opened and never closed: closed (PDF), the whole text isolated (FSI ... PDI).
  CHECK(esc("abc\u202edef") == "\u2068abc\u202edef\u202c\u2069");
  CHECK(esc("\u2067x\u202ay") == "\u2068\u2067x\u202ay\u202c\u2069\u2069");
  CHECK(esc("\u202bq\u202c") == "\u2068\u202bq\u202c\u2069");
}

TEST_CASE("report: NUL, control characters and a right-to-left override in a session stay out of the page",
          "[functional]") {
  std::string text = fixtureText("headon-points-3.5s.json");
  const auto at = text.find("\"participant\": \"\"");
  REQUIRE(at != std::string::npos);
  text.replace(at, 17, R"("participant": "P\u0000\u0007\u001b[31m\u202eevil")");
  const auto d = text.find("\"description\": \"");
  REQUIRE(d != std::string::npos);
  text.insert(d + 16, R"(x\u0001\u202ey )");
  const auto html = pav::report::sessionReportHtml(scratchSession("controls", text));
  for (const char c : html) {
    const auto u = static_cast<unsigned char>(c);
    INFO(static_cast<int>(u));
    REQUIRE((u >= 0x20 || c == '\n' || c == '\t'));
    REQUIRE(u != 0x7f);
  }
  // Every right-to-left override sits inside an isolate that also closes it.
  const std::string rlo = "\u202e", fsi = "\u2068", pdf = "\u202c", pdi = "\u2069";
  REQUIRE(count(html, rlo) >= 1);
  for (auto p = html.find(rlo); p != std::string::npos; p = html.find(rlo, p + 1)) {
    const auto open = html.rfind(fsi, p), close = html.find(pdi, p), closes = html.find(pdf, p);
    REQUIRE(open != std::string::npos);
    REQUIRE(close != std::string::npos);
    CHECK(closes < close);
    CHECK(html.substr(open, p - open).find(pdi) == std::string::npos);
  }
  CHECK(html.find("\u2400") != std::string::npos);  // the NUL is shown, not dropped silently
}

TEST_CASE("the page of a session with probes shows the TLX and every SAGAT item against its truth",
          "[functional]") {
  namespace r = pav::recordings;
  const fs::path d = scratch("probes");
  const std::string path = (d / "s.json").string();
  fs::copy_file(fixture("headon-points-3.5s.json"), path);
  r::Sagat g;
  g.source = "window";
  r::SagatProbe p;
  p.tick = 1000;
  p.t_s = 1.0;
  r::SagatItem right;
  right.query = r::SagatQuery::kObstacle;
  right.truth = {9.0, 61.0};
  right.answer = {r::SagatAnswer::Kind::kValue, 10.0, 60.0};
  r::SagatItem wrong;
  wrong.query = r::SagatQuery::kAltitude;
  wrong.truth = {1.0, std::nullopt};
  p.items = {right, wrong};  // the altitude's "don't know"
  g.probes = {p};
  r::addSagatToSession(path, g);
  r::Tlx t;
  t.ratings = {70, 20, 55, 35, 60, 25};
  r::addTlxToSession(path, t);
  const auto html = pav::report::sessionReportHtml(path);
  CHECK(count(html, "id=\"probes\"") == 1);
  CHECK_THAT(html, Catch::Contains("Mental demand") && Catch::Contains(">44.17</td>"));
  CHECK_THAT(html,
             Catch::Contains("9 m, 2 o'clock (61&deg;)") && Catch::Contains("10 m, 2 o'clock (60&deg;)"));
  CHECK_THAT(html, Catch::Contains("don't know") && Catch::Contains("class=\"SAFE\">right") &&
                       Catch::Contains("class=\"CRASH\">wrong"));
  CHECK_THAT(html, Catch::Contains("score 0.5"));
  CHECK(html.find("&amp;deg;") == std::string::npos);
  // A session without either has no such section.
  CHECK(pav::report::sessionReportHtml(fixture("headon-points-3.5s.json")).find("id=\"probes\"") ==
        std::string::npos);
}
