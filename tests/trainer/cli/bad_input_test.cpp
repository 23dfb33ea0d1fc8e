// The bad-input and fault corpus of the reliability review (design/reviews/reliability-2026-12-15.md), one
// row per case class: every row must end with its exit status and a message naming file, field and value, and
// no row may change an earlier session, the scenario or a crash's journal.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "trainer/cli/run_cli.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using Result = pav::test::CliRun;
using pav::test::slurp;

const fs::path& dir() {
  static const fs::path d = fs::temp_directory_path() / ("pav_bad_input." + std::to_string(::getpid()));
  return d;
}

std::string at(const std::string& name) {
  return (dir() / name).string();
}

// timeout: a hang (the sensor-rate case) must fail the test, not stall it.
Result run(const std::string& args) {
  return pav::test::runCli(dir(), args, "", 60);
}

void put(const std::string& name, const std::string& text) {
  std::ofstream(at(name), std::ios::binary) << text;
}

json load(const std::string& name) {
  return json::parse(std::ifstream(at(name)));
}

// A scenario derived from the shipped head-on one by one change.
void scenario(const std::string& name, const std::function<void(json&)>& change,
              const char* base = PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json") {
  json s = json::parse(std::ifstream(base));
  change(s);
  put(name, s.dump());
}

// A session derived from the recorded one by one change of its frames.
void session(const std::string& name, const std::function<void(json&)>& change) {
  json s = load("base.json");
  change(s["frames"]);
  put(name, s.dump());
}

// A session derived from the recorded one by one change anywhere in it.
void sessionWith(const std::string& name, const std::function<void(json&)>& change) {
  json s = load("base.json");
  change(s);
  put(name, s.dump());
}

void setUp() {
  fs::remove_all(dir());
  fs::create_directories(dir());
  fs::copy_file(PAV_SOURCE_DIR "/assets/scenarios/paper-headon.json", at("s.json"));
  REQUIRE(run("fly --scenario s.json --duration 2 --record base.json").status == 0);
  // A crash's journal: the header and a few frame lines of base.json.
  {
    const json b = load("base.json");
    std::ofstream j(at("crash.json.journal"));
    j << json{{"journal", "pavtrainer-journal"}, {"version", 1}, {"header", b["header"]}}.dump() << "\n";
    for (int i = 0; i < 5; ++i) j << json{{"frame", b["frames"][i]}}.dump() << "\n";
    std::ofstream w(at("swapj.json.journal"));
    w << json{{"journal", "pavtrainer-journal"}, {"version", 1}, {"header", b["header"]}}.dump() << "\n";
    for (int i : {0, 2, 1, 3}) w << json{{"frame", b["frames"][i]}}.dump() << "\n";
  }
  scenario("mass_tiny.json", [](json& s) { s["vehicle"]["mass"] = 1e-300; });
  scenario("mass_huge.json", [](json& s) { s["vehicle"]["mass"] = 1e308; });
  scenario("inertia_tiny.json", [](json& s) { s["vehicle"]["inertia"] = {1e-300, 1e-300, 1e-300}; });
  scenario("gravity_huge.json", [](json& s) { s["vehicle"]["gravity"] = 1e300; });
  scenario("v0_huge.json", [](json& s) { s["vehicle"]["initial_velocity"] = {1e300, 0, 0}; });
  scenario("duration_huge.json", [](json& s) { s["duration"] = 1e308; });
  scenario("speed_huge.json", [](json& s) { s["pilot"]["speed"] = 1e300; });
  scenario("obstacle_v_huge.json", [](json& s) { s["obstacles"][0]["velocity"] = {1e300, 0, 0}; });
  const char* stereo = PAV_SOURCE_DIR "/assets/scenarios/pedestrian-headon-stereo.json";
  scenario(
      "rate_huge.json", [](json& s) { s["sensor"]["rate_hz"] = 1e300; }, stereo);
  scenario(
      "rate_tiny.json", [](json& s) { s["sensor"]["rate_hz"] = 1e-300; }, stereo);
  scenario(
      "rate_fast.json", [](json& s) { s["sensor"]["rate_hz"] = 1e12; }, stereo);
  scenario(
      "max_age_huge.json", [](json& s) { s["sensor"]["max_age_s"] = 1e300; }, stereo);
  scenario(
      "latency_huge.json", [](json& s) { s["sensor"]["latency_s"] = 1e300; }, stereo);
  const std::string deep(100000, '[');
  put("deep_array.json", "{\"vehicle\": " + deep + std::string(100000, ']') + "}");
  std::string nested = "{\"zz\": ";
  for (int i = 0; i < 100000; ++i) nested += "{\"a\":";
  put("deep_object.json", nested + "1" + std::string(100001, '}'));
  put("deep_top.json", deep + std::string(100000, ']'));
  put("deep_case.json", "{\"params\": " + deep + std::string(100000, ']') + "}");
  put("deep_pilot.json", "{\"type\":\"timeline\",\"keyframes\":" + deep + std::string(100000, ']') + "}");
  put("dup_mass.json", R"({"vehicle": {"mass": -1, "mass": 4.0}})");
  put("dup_duration.json", R"({"duration": 30, "duration": 99})");
  {
    std::string big = "{\"zz\": [";
    for (int i = 0; i < 1000000; ++i) big += i ? ",1" : "1";
    put("big_key.json", big + "]}");
  }
  put("case.json", R"({"params": {"mu": 20}})");
  fs::create_directories(at("folder.json"));
  fs::create_directories(at("folder.journal"));
  REQUIRE(::mkfifo(at("fifo.json").c_str(), 0644) == 0);
  {
    std::ofstream d(at("deep.journal"));
    d << slurp(at("crash.json.journal")) << "{\"frame\": " << deep << std::string(100000, ']') << "}\n";
  }
  session("reversed.json", [](json& f) { std::reverse(f.begin(), f.end()); });
  session("swapped.json", [](json& f) { std::swap(f[1], f[2]); });
  session("duplicated.json", [](json& f) { f.insert(f.begin() + 1, f[1]); });
  session("negative_tick.json", [](json& f) { f[3]["tick"] = -5; });
  session("bad_t.json", [](json& f) { f[3]["t"] = f[3]["t"].get<double>() + 0.001; });
  put("existing.json", slurp(at("base.json")));
  // Found by an earlier review: event types, a header that contradicts its scenario, ambiguous motion, keys
  // as written.
  const auto event = [](const char* type) {
    return [type](json& s) {
      s["events"].push_back({{"tick", 0}, {"t", 0.0}, {"type", type}, {"detail", ""}});
    };
  };
  sessionWith("meteor.json", event("meteor"));
  sessionWith("misspelt_event.json", event("soi_entr"));
  sessionWith("component_event.json", event("haptics_saturated"));
  sessionWith("header_seed.json", [](json& s) { s["header"]["seed"] = 99; });
  sessionWith("header_rate.json", [](json& s) { s["header"]["rates"]["physics_hz"] = 500; });
  scenario("velocity_and_path.json", [](json& s) {
    s["obstacles"][0]["velocity"] = {1, 0, 0};
    s["obstacles"][0]["waypoints"] = {{{"t", 0}, {"center", {12, 0, 1}}}, {{"t", 5}, {"center", {14, 0, 1}}}};
  });
  scenario("pilot_tilt.json", [](json& s) { s["pilot"]["max_tilt_deg"] = 90; });
  {
    json p = json::parse(std::ifstream(PAV_SOURCE_DIR "/assets/pilots/careless.json"));
    p["max_tilt_deg"] = 90;
    put("careless_tilt.json", p.dump());
  }
  put("fov.json", R"({"params": {"fov_h_deg": 361}})");
  put("hat16.txt", "03000000de280000ff11000001000000,Test Pad,a:b0,dpup:h0.16,platform:Linux,\n");
  put("windows.txt", "03000000de280000ff11000001000000,Test Pad,a:b0,zzz:b1,platform:Windows,\n");
  scenario("haptics_gain.json", [](json& s) { s["haptics"] = {{"law", "force"}, {"gain", -2}}; });
  scenario("haptics_law.json", [](json& s) { s["haptics"] = {{"law", "rumble"}}; });
}

// A UDP port held for the "port taken" row (released when the test ends).
struct HeldPort {
  int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  int port = 0;
  HeldPort() {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    socklen_t n = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    port = ntohs(a.sin_port);
  }
  ~HeldPort() { ::close(fd); }
};

struct Case {
  const char* what;
  std::string args;
  int status;
  std::string expect;  // in the message
};

}  // namespace

TEST_CASE("bad-input corpus: exit 2 naming file, field and value, nothing earlier lost", "[functional]") {
  setUp();
  const std::string scenario_text = slurp(at("s.json")), base_text = slurp(at("base.json")),
                    journal_text = slurp(at("crash.json.journal")),
                    existing_text = slurp(at("existing.json"));
  const std::string fly = "fly --duration 1 --scenario ";
  const HeldPort held;
  const std::string taken = std::to_string(held.port);
  const Case cases[] = {
      // haptics: law, gain, ports and hosts
      {"unknown haptic law", fly + "s.json --haptics forse --record o.json", 2, "--haptics = forse"},
      {"unknown haptic law in the scenario", fly + "haptics_law.json --record o.json", 2,
       "haptics_law.json: haptics.law = \"rumble\": must be force, stiffness, vibration, filter or off"},
      {"negative haptic gain", fly + "s.json --haptics force --set haptics.gain=-1 --record o.json", 2,
       "haptics.gain = -1: must be in [0, 100]"},
      {"NaN haptic gain", fly + "s.json --haptics force --set haptics.gain=nan --record o.json", 2,
       "haptics.gain = \"nan\""},
      {"negative haptic gain in the scenario", fly + "haptics_gain.json --record o.json", 2,
       "haptics_gain.json: haptics.gain = -2"},
      {"haptic UDP port out of range",
       fly + "s.json --haptics force --haptics-udp 127.0.0.1:70000 --record o.json", 2,
       "--haptics-udp = 127.0.0.1:70000: the port must be an integer in [1, 65535]"},
      {"haptic UDP host unresolvable",
       fly + "s.json --haptics force --haptics-udp no-such-host.invalid:9000 --record o.json", 2,
       "the host \"no-such-host.invalid\" does not resolve"},
      {"haptic UDP without a law", fly + "s.json --haptics-udp 127.0.0.1:9000 --record o.json", 2,
       "--haptics-udp = 127.0.0.1:9000: needs a haptic law"},
      {"listen port out of range", "haptics listen --port 0", 2,
       "--port = 0: must be an integer in [1, 65535]"},
      {"listen port not a number", "haptics listen --port 12ab", 2, "--port = 12ab"},
      {"listen port taken", "haptics listen --port " + taken, 2,
       "--port = " + taken + ": the port is already taken"},
      {"listen bind host unresolvable", "haptics listen --port 1 --bind no-such-host.invalid", 2,
       "--bind = no-such-host.invalid: the host"},
      // F1, F3: the file policy
      {"re-run over a crash's journal", fly + "s.json --record crash.json", 2,
       "pavtrainer recover crash.json.journal"},
      {"experiment over a crash's journal", "experiment --duration 1 --scenario s.json --record crash.json",
       2, "pavtrainer recover"},
      {"record onto the scenario", fly + "s.json --record s.json", 2,
       "s.json: --record = s.json: is also an input"},
      {"record onto the scenario by another name", fly + "s.json --record ./s.json", 2, "is also an input"},
      {"export onto its session", "export base.json --csv base.json", 2,
       "--csv = base.json: is also an input"},
      {"replay onto its session", "replay base.json --set field.mu=30 --record base.json", 2,
       "is also an input"},
      {"existing session kept", fly + "s.json --record existing.json", 2,
       "exists already; nothing was overwritten (give --overwrite"},
      {"replay --record onto an existing session",
       "replay base.json --set field.mu=30 --record existing.json", 2, "give --overwrite"},
      {"recover onto an existing session", "recover crash.json.journal --output existing.json", 2,
       "--overwrite"},
      {"record onto a device", fly + "s.json --record /dev/null", 2,
       "/dev/null: --record = /dev/null: is a character device"},
      {"record onto a fifo", fly + "s.json --record fifo.json", 2, "is a fifo"},
      {"plot and record on one path", fly + "s.json --record one.json --plot one.json", 2, "another output"},
      {"record into a missing folder", fly + "s.json --record nowhere/x.json", 2, "does not exist"},
      {"record into /proc", fly + "s.json --record /proc/x.json", 2, "/proc/x.json"},
      // F2, F8: extreme physical values
      {"mass 1e-300", fly + "mass_tiny.json --record o.json", 2,
       "mass_tiny.json: vehicle.mass = 1e-300: must be in"},
      {"mass 1e308", fly + "mass_huge.json --record o.json", 2,
       "mass_huge.json: vehicle.mass = 1e+308: must be in"},
      {"inertia 1e-300", fly + "inertia_tiny.json --record o.json", 2, "vehicle.inertia[0] = 1e-300"},
      {"gravity 1e300", fly + "gravity_huge.json --record o.json", 2, "vehicle.gravity = 1e+300"},
      {"initial velocity 1e300", fly + "v0_huge.json --record o.json", 2,
       "vehicle.initial_velocity[0] = 1e+300"},
      {"pilot speed 1e300", fly + "speed_huge.json --record o.json", 2, "pilot.speed"},
      {"obstacle velocity 1e300", fly + "obstacle_v_huge.json --record o.json", 2,
       "obstacles[0].velocity[0] = 1e+300"},
      {"scenario duration 1e308", "fly --scenario duration_huge.json --record o.json", 2,
       "duration = 1e+308: must be in"},
      {"--duration 1e12", "fly --scenario s.json --duration 1e12 --record o.json", 2,
       "--duration = 1e+12: must be in"},
      {"--duration 1e300", "fly --scenario s.json --duration 1e300 --record o.json", 2,
       "--duration = 1e+300"},
      // The NASA-TLX: an answer nobody can give (a cruise pilot, no window), a kind that does not exist.
      {"--tlx without anyone to answer", "fly --scenario s.json --tlx raw --record o.json", 2,
       "--tlx = raw: needs --view"},
      {"--tlx sometimes", "fly --scenario s.json --tlx sometimes --record o.json", 2,
       "--tlx = sometimes: must be raw"},
      // SAGAT probes: nobody to answer them, one past the end, times or queries that are not.
      {"--sagat without anyone to answer", "fly --scenario s.json --sagat 0 --record o.json", 2,
       "--sagat = 0: needs --view"},
      {"--sagat past the end", "fly --scenario s.json --duration 1 --sagat 0.5,5 --record o.json", 2,
       "--sagat = 0.5,5: a probe time is past the end of the flight"},
      {"--sagat soon", "fly --scenario s.json --sagat soon --record o.json", 2,
       "--sagat = soon: each probe time must be a number"},
      {"--sagat-queries wall", "fly --scenario s.json --sagat 0 --sagat-queries wall --record o.json", 2,
       "--sagat-queries = wall: \"wall\" is not a query"},
      // F5, F6: sensor timing
      {"sensor rate 1e300", fly + "rate_huge.json --record o.json", 2, "sensor.rate_hz = 1e+300: must be in"},
      {"sensor rate 1e-300", fly + "rate_tiny.json --record o.json", 2, "sensor.rate_hz = 1e-300"},
      {"sensor rate 1e12", fly + "rate_fast.json --record o.json", 2, "sensor.rate_hz = 1000000000000"},
      {"sensor max age 1e300", fly + "max_age_huge.json --record o.json", 2, "sensor.max_age_s = 1e+300"},
      {"sensor latency 1e300", fly + "latency_huge.json --record o.json", 2, "sensor.latency_s = 1e+300"},
      // F4, F10, F11: JSON files
      {"deep array in a known key", fly + "deep_array.json --record o.json", 2,
       "deep_array.json: JSON nested too deep"},
      {"deep object in an unknown key", fly + "deep_object.json", 2, "nested too deep"},
      {"deep top level", fly + "deep_top.json", 2, "nested too deep"},
      {"deep field case", "field --input deep_case.json", 2, "deep_case.json: JSON nested too deep"},
      {"deep pilot script", fly + "s.json --pilot script:deep_pilot.json", 2,
       "deep_pilot.json: JSON nested too deep"},
      {"deep journal line", "recover deep.journal --output deep_out.json", 2, "deep.journal: line 7"},
      {"duplicate key mass", fly + "dup_mass.json", 2,
       "dup_mass.json: vehicle.mass = (given twice): duplicate key"},
      {"duplicate key duration", fly + "dup_duration.json", 2, "duration = (given twice)"},
      {"unknown key holding a big array", fly + "big_key.json", 2,
       "zz = [an array of 1000000 values]: unknown key"},
      {"scenario is a folder", fly + "folder.json", 2,
       "--scenario = folder.json: is neither a file nor a built-in name"},
      {"journal is a folder", "recover folder.journal", 2,
       "folder.journal: journal = folder.journal: is a folder"},
      {"mapping file is a folder", "devices --mappings folder.json", 2, "is a folder"},
      {"missing stick config", fly + "s.json --stick nope.json", 2,
       "--stick = nope.json: is neither a file nor a built-in name"},
      // F11: command-line values
      {"--seed -1", fly + "s.json --seed -1", 2, "--seed = -1: must be an integer"},
      {"--seed 2^64", fly + "s.json --seed 18446744073709551616", 2, "--seed = 18446744073709551616"},
      {"--extent inf", "field --input case.json --grid xy --extent inf --csv g.csv", 2, "--extent = inf"},
      {"--extent nan", "field --input case.json --grid xy --extent nan --csv g.csv", 2, "--extent = nan"},
      {"--extent -5", "field --input case.json --grid xy --extent -5 --csv g.csv", 2, "--extent = -5"},
      // F9: frame order
      {"export of reversed frames", "export reversed.json --csv e.csv", 2, "reversed.json: frames[1].tick"},
      {"analyze of reversed frames", "analyze reversed.json", 2, "frames[1].tick"},
      {"swapped frames", "export swapped.json --csv e.csv", 2,
       "swapped.json: frames[2].tick = 5: ticks must increase"},
      {"duplicated frame", "analyze duplicated.json", 2, "frames[2].tick"},
      {"negative tick", "replay negative_tick.json", 2, "negative_tick.json: frames[3].tick = -5"},
      {"t not tick / physics_hz", "analyze bad_t.json", 2, "bad_t.json: frames[3].t"},
      {"recover of swapped journal lines", "recover swapj.json.journal", 2,
       "swapj.json.journal: line 4.frame.tick = 5"},
      // F9, F11: event types, the header against its scenario, one motion per obstacle, keys as written
      {"unknown event type", "analyze meteor.json", 2,
       "meteor.json: events[0].type = \"meteor\": is not an event type"},
      {"misspelt runner event type", "export misspelt_event.json --csv e.csv", 2,
       "events[0].type = \"soi_entr\""},
      {"header seed against its scenario", "replay header_seed.json", 2,
       "header_seed.json: header.seed = 99: contradicts header.scenario.seed = 1"},
      {"header rate against its scenario", "analyze header_rate.json", 2,
       "header.rates.physics_hz = 500: contradicts header.scenario.rates.physics_hz = 1000"},
      {"obstacle with velocity and waypoints", fly + "velocity_and_path.json --record o.json", 2,
       "velocity_and_path.json: obstacles[0].velocity = [1.0,0.0,0.0]: and waypoints are both given"},
      {"scenario pilot tilt in degrees", fly + "pilot_tilt.json", 2,
       "pilot_tilt.json: pilot.max_tilt_deg = 90.0: must be in (0, 85.94)"},
      {"pilot script tilt in degrees", fly + "s.json --pilot script:careless_tilt.json", 2,
       "careless_tilt.json: max_tilt_deg = 90.0: must be in (0, 85.94)"},
      {"field case key as written", "field --input fov.json", 2, "fov.json: params.fov_h_deg = 361"},
      {"hat mask 16", "devices --mappings hat16.txt", 2, "hat16.txt: line 1: element 'dpup:h0.16'"},
      {"unknown command", "launch", 2, "command = launch: unknown command (one of fly"},
      // the documented correct behaviour
      {"a valid session still reads", "analyze base.json", 0, ""},
      {"another platform's mapping line is skipped", "devices --mappings windows.txt", 0, ""},
      {"a component's own event type reads", "analyze component_event.json", 0, ""},
  };
  for (const auto& c : cases) {
    INFO(c.what << ": pavtrainer " << c.args);
    const auto r = run(c.args);
    INFO(r.err);
    CHECK(r.status == c.status);
    if (!c.expect.empty()) CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(r.err.size() < 600);  // a short message, never the bad value whole
    if (c.status == 2) {
      CHECK_FALSE(fs::exists(at("o.json")));
      CHECK_FALSE(fs::exists(at("o.json.journal")));
      CHECK_FALSE(fs::exists(at("crash.json")));
      CHECK_FALSE(fs::exists(at("one.json")));
    }
    // Nothing earlier is lost: the scenario, the session, the crash's journal, the existing session.
    CHECK(slurp(at("s.json")) == scenario_text);
    CHECK(slurp(at("base.json")) == base_text);
    CHECK(slurp(at("crash.json.journal")) == journal_text);
    CHECK(slurp(at("existing.json")) == existing_text);
  }
  CHECK(fs::is_character_file("/dev/null"));
  // --overwrite is the deliberate way past the policy.
  CHECK(run(fly + "s.json --record existing.json --overwrite").status == 0);
  CHECK(run(fly + "s.json --record crash.json --overwrite").status == 0);
  CHECK_FALSE(fs::exists(at("crash.json.journal")));
  fs::remove_all(dir());
}

TEST_CASE("replay of an aborted session matches its recorded frames", "[functional]") {
  setUp();
  json s = load("base.json");
  auto& f = s["frames"];
  f.erase(f.begin() + 150, f.end());  // as if SIGTERM had ended it at frame 150
  s["summary"]["status"] = "aborted";
  put("aborted.json", s.dump());
  const auto r = run("replay aborted.json");
  CHECK(r.status == 0);
  std::system(
      ("cd " + dir().string() + " && " + PAV_TRAINER_EXE + " replay aborted.json > replay.txt").c_str());
  CHECK(slurp(at("replay.txt"))
            .find("matched all 150 recorded frames bit for bit (session aborted at t = 0.745 s)") !=
        std::string::npos);
  // A recovered journal is aborted too.
  REQUIRE(run("recover crash.json.journal").status == 0);
  CHECK(run("replay crash.json").status == 0);
  fs::remove_all(dir());
}
