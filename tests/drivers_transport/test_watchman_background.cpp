// The Watchman receivers' range and config reads, played by DeviceSession in the background
// (valve_protocol.hpp kStartupWatchman) against their real captures: the control transfers in
// capture order (every "status=-32 (xN)" stall run, then the reply that followed it), the
// config chunk replies, and the receivers' own IMU stream. The real Valve protocol table and
// parser run; only the transport is scripted. Checked: the stream flows from the first report
// while the reads still stall, no sample is lost, the config's bias/scale apply from the report
// after it arrived (against the formula with the config file's numbers), and a config that
// never arrives or arrives corrupt ends in one log line with the stream untouched.
//
// Host pacing is the test's own: one report every 10 ms of session time and a pump every 1 ms
// (the parser times samples by the device clock, so this changes no sample). The stalls are
// replayed by count, as captured; the capture collapsed the chunk replies out of the 0x11 stall
// run ("(x246)"), so how those stalls fell between the chunks is not known: they are spread
// evenly over the chunks here.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "proprio/drivers/device_session.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "scripted_transport.hpp"

namespace pd = proprio::drivers;
namespace pt = proprio::test;

namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr int kReportEveryMs = 10;

struct Receiver {
  const char* name;        // parser name
  const char* product;
  const char* dir;         // under shared/data/hid
  const char* prefix;      // capture file prefix
  const char* stream;      // IMU stream file suffix
  int imu_report_samples;  // minimum samples expected in the window (sanity)
};

const Receiver kIndex{"watchman-index-controller", "Valve Index controller (Watchman receiver)", "valve-index",
                      "watchman-28de-2102-index-controller", "-ep81-report-0x23.hex", 200};
const Receiver kWand{"watchman-vive-wand", "HTC Vive wand (Watchman receiver)", "valve-vive",
                     "watchman-28de-2101-vive-wand", "-ep81-report-0x23.hex", 150};

std::string path_of(const Receiver& rx, const std::string& suffix) {
  return std::string(PROPRIO_SHARED_DIR) + "/data/hid/" + rx.dir + "/" + rx.prefix + suffix;
}

std::vector<std::uint8_t> hex_bytes(const std::string& text) {
  std::vector<std::uint8_t> out;
  std::istringstream in(text);
  std::string byte;
  while (in >> byte) out.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
  return out;
}

// The GET_REPORT(feature) lines of a *-control.txt: per report id, each reply with the stall
// run before it, and the stalls after the last reply (the 0x11 run, whose replies are the
// chunk file).
struct ControlReplay {
  std::map<std::uint8_t, std::deque<int>> runs;
  std::map<std::uint8_t, std::deque<std::vector<std::uint8_t>>> replies;
  std::map<std::uint8_t, int> trailing_stalls;
};

ControlReplay read_control(const std::string& path) {
  ControlReplay r;
  std::ifstream in(path);
  std::string line;
  const std::string get = "IN  bmRequestType=a1 bRequest=01 wValue=03";
  while (std::getline(in, line)) {
    if (line.rfind(get, 0) != 0) continue;
    const auto id = static_cast<std::uint8_t>(std::stoul(line.substr(get.size(), 2), nullptr, 16));
    const int status = std::stoi(line.substr(line.find("status=") + 7));
    int repeat = 1;
    if (const auto x = line.find("(x"); x != std::string::npos) repeat = std::stoi(line.substr(x + 2));
    if (status != 0) {
      r.trailing_stalls[id] += repeat;
      continue;
    }
    const auto data = line.find("data: ");
    for (int i = 0; i < repeat; ++i) {
      r.runs[id].push_back(r.trailing_stalls[id]);
      r.trailing_stalls[id] = 0;
      r.replies[id].push_back(hex_bytes(line.substr(data + 6)));
    }
  }
  return r;
}

// The script for one receiver: radio commands succeed; range, 0x10 and 0x11 stall and answer
// as captured.
struct Capture {
  std::shared_ptr<pt::TransportScript> script = std::make_shared<pt::TransportScript>();
  std::vector<std::vector<std::uint8_t>> chunks;
  std::vector<std::vector<std::uint8_t>> reports;
  int range_stalls = 0, start_stalls = 0, chunk_stalls = 0;
};

bool load(const Receiver& rx, Capture& c, std::string& error) {
  const ControlReplay control = read_control(path_of(rx, "-control.txt"));
  pd::HexFile chunks, stream;
  if (!pd::read_hex_file(path_of(rx, "-config-0x11-chunks.hex"), chunks, error)) return false;
  if (!pd::read_hex_file(path_of(rx, rx.stream), stream, error)) return false;
  for (const auto& r : chunks.reports) c.chunks.push_back(r.bytes);
  for (const auto& r : stream.reports) c.reports.push_back(r.bytes);
  for (std::uint8_t id : {std::uint8_t{0x01}, std::uint8_t{0x10}}) {
    if (control.replies.count(id) == 0) {
      error = "no reply to 0x" + std::to_string(id) + " in the control capture";
      return false;
    }
    c.script->feature_sequences[id] = control.replies.at(id);
    c.script->stall_runs[id] = control.runs.at(id);
  }
  c.range_stalls = control.runs.at(0x01).front();
  c.start_stalls = control.runs.at(0x10).front();
  c.chunk_stalls = control.trailing_stalls.count(0x11) ? control.trailing_stalls.at(0x11) : 0;
  const std::size_t n = c.chunks.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int share = c.chunk_stalls / static_cast<int>(n) + (static_cast<int>(i) < c.chunk_stalls % static_cast<int>(n));
    c.script->stall_runs[0x11].push_back(share);
    c.script->feature_sequences[0x11].push_back(c.chunks[i]);
  }
  return true;
}

struct Delivered {
  pd::ImuSample sample;
  std::size_t report = 0;  // index of the report it came from
  pd::BackgroundState background = pd::BackgroundState::none;  // after the pump that delivered it
};

struct Collect final : pd::SampleSink {
  std::vector<pd::ImuSample> samples;
  void on_report(const pd::DeviceIdentity&, const pd::ParsedReport& r, std::int64_t) noexcept override {
    samples.insert(samples.end(), r.samples.begin(), r.samples.begin() + static_cast<std::ptrdiff_t>(r.count));
  }
};

struct Replayed {
  std::vector<Delivered> delivered;
  std::vector<std::string> log;
  std::int64_t background_ended_ns = -1;  // the pump at which background() left running
  std::size_t reports_before_end = 0;     // reports read before that
  pd::SessionStats stats;
  pd::SessionState state = pd::SessionState::idle;
  pd::BackgroundState background = pd::BackgroundState::none;
  std::size_t requests_at_end = 0;        // GET calls when the background ended
  std::size_t requests_total = 0;
};

// Starts the real session on `c`, then pumps every 1 ms, a report arriving every 10 ms, until
// every report is read and `tail_ms` more have passed.
Replayed replay(const Receiver& rx, Capture& c, pd::SessionOptions options = {}, int tail_ms = 100) {
  Replayed run;
  pd::DeviceIdentity id;
  id.name = rx.name;
  id.product = rx.product;
  id.path = "/dev/hidraw7";
  pd::SessionDeps deps;
  deps.sleep_ms = [](std::uint32_t) { ADD_FAILURE() << "a Watchman session must not sleep"; };
  auto lines = std::make_shared<std::vector<std::string>>();
  deps.log = [lines](std::string_view line) { lines->emplace_back(line); };
  pd::DeviceSession s(std::make_unique<pt::ScriptedTransport>(c.script, id), deps, options);
  EXPECT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(c.script->count('G'), 0u) << "start-up must not wait for a background read";
  EXPECT_EQ(s.background(), pd::BackgroundState::running);

  Collect sink;
  std::size_t next = 0, read = 0;
  const std::int64_t end_ms = static_cast<std::int64_t>(c.reports.size()) * kReportEveryMs + tail_ms;
  for (std::int64_t t = 0; t <= end_ms && s.state() == pd::SessionState::running; ++t) {
    if (next < c.reports.size() && t == static_cast<std::int64_t>(next) * kReportEveryMs) {
      c.script->inputs.push_back(c.reports[next++]);
    }
    const std::size_t before = sink.samples.size();
    const std::size_t queued = c.script->inputs.size();
    s.pump(t * kMs, 0, sink);
    const bool got_report = c.script->inputs.size() < queued;
    for (std::size_t i = before; i < sink.samples.size(); ++i) {
      run.delivered.push_back({sink.samples[i], read, s.background()});
    }
    if (got_report) ++read;
    if (run.background_ended_ns < 0 && s.background() != pd::BackgroundState::running) {
      run.background_ended_ns = t * kMs;
      run.reports_before_end = read;
      run.requests_at_end = c.script->count('G');
    }
  }
  run.log = *lines;
  run.stats = s.stats();
  run.state = s.state();
  run.background = s.background();
  run.requests_total = c.script->count('G');
  return run;
}

// What a parser that never got a config makes of the same reports: the reference stream,
// and for each sample the report it came from.
std::vector<pd::ImuSample> decode_with_defaults(const Receiver& rx, const Capture& c,
                                                std::vector<std::size_t>* from_report = nullptr) {
  std::string error;
  auto parser = pd::make_parser(rx.name, {}, error);
  EXPECT_NE(parser, nullptr) << error;
  std::vector<pd::ImuSample> out;
  if (!parser) return out;
  pd::ParsedReport r;
  for (std::size_t i = 0; i < c.reports.size(); ++i) {
    EXPECT_EQ(parser->parse(c.reports[i], r), pd::ParseError::none);
    out.insert(out.end(), r.samples.begin(), r.samples.begin() + static_cast<std::ptrdiff_t>(r.count));
    if (from_report != nullptr) from_report->insert(from_report->end(), r.count, i);
  }
  return out;
}

struct Calibration {
  float acc_bias[3]{0, 0, 0}, acc_scale[3]{1, 1, 1}, gyro_bias[3]{0, 0, 0}, gyro_scale[3]{1, 1, 1};
};

// The config file's numbers, read here with nlohmann (not the decoder's reader): Index
// configs keep them under "imu", Vive configs at the top level; a missing field is 1 / 0.
Calibration read_calibration(const std::string& path) {
  Calibration cal;
  std::ifstream in(path);
  const nlohmann::json doc = nlohmann::json::parse(in);
  const nlohmann::json& imu = doc.contains("imu") ? doc["imu"] : doc;
  auto take = [&](const char* key, float (&v)[3]) {
    if (!imu.contains(key)) return;
    for (std::size_t i = 0; i < 3; ++i) v[i] = imu[key][i].get<float>();
  };
  take("acc_bias", cal.acc_bias);
  take("acc_scale", cal.acc_scale);
  take("gyro_bias", cal.gyro_bias);
  take("gyro_scale", cal.gyro_scale);
  return cal;
}

void expect_same_stream(const std::vector<Delivered>& got, const std::vector<pd::ImuSample>& want) {
  ASSERT_EQ(got.size(), want.size()) << "every sample the capture holds, once";
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].sample.t_ns, want[i].t_ns) << i;
    ASSERT_EQ(got[i].sample.seq, want[i].seq) << i;
  }
}

void expect_default_values(const Delivered& d, const pd::ImuSample& def, std::size_t i) {
  for (int a = 0; a < 3; ++a) {
    ASSERT_EQ(d.sample.acc_mps2[a], def.acc_mps2[a]) << "sample " << i << " axis " << a;
    ASSERT_EQ(d.sample.gyr_radps[a], def.gyr_radps[a]) << "sample " << i << " axis " << a;
  }
}

#define REQUIRE_RECEIVER_CAPTURE(rx)                                                                  \
  do {                                                                                                \
    if (!std::filesystem::exists(path_of(rx, "-control.txt"))) {                                     \
      GTEST_SKIP() << "SKIPPED LOUDLY: " << path_of(rx, "-control.txt") << " is missing; no real capture"; \
    }                                                                                                 \
  } while (0)

// (1) and (2) on one receiver's capture.
void check_background_config(const Receiver& rx) {
  Capture c;
  std::string error;
  ASSERT_TRUE(load(rx, c, error)) << error;
  ASSERT_GT(c.chunk_stalls, 0) << "the capture's 0x11 reads stalled";
  const Replayed run = replay(rx, c);
  std::vector<std::size_t> from_report;
  const std::vector<pd::ImuSample> defaults = decode_with_defaults(rx, c, &from_report);
  ASSERT_GE(defaults.size(), static_cast<std::size_t>(rx.imu_report_samples));

  ASSERT_EQ(run.state, pd::SessionState::running);
  ASSERT_EQ(run.background, pd::BackgroundState::applied) << (run.log.empty() ? "" : run.log.front());
  // Every captured stall was met and ridden out: one request per stall plus one per reply.
  const int stalls = c.range_stalls + c.start_stalls + c.chunk_stalls;
  EXPECT_EQ(run.stats.background_stalls, static_cast<std::uint64_t>(stalls));
  EXPECT_EQ(run.stats.background_requests, static_cast<std::uint64_t>(stalls) + 2 + c.chunks.size());
  EXPECT_TRUE(c.script->feature_sequences[0x11].empty()) << "every chunk up to the zero-length one was read";
  EXPECT_EQ(run.requests_total, run.requests_at_end) << "no request after the fetch ended";
  ASSERT_EQ(run.log.size(), 1u);
  EXPECT_NE(run.log[0].find(std::string(rx.product) + " (/dev/hidraw7): background reads done ("), std::string::npos)
      << run.log[0];
  EXPECT_NE(run.log[0].find(std::to_string(stalls) + " stalled requests); the decoder now applies them"),
            std::string::npos)
      << run.log[0];

  // (1) The stream ran from the first report, while the reads still stalled, and lost nothing.
  expect_same_stream(run.delivered, defaults);
  ASSERT_FALSE(run.delivered.empty());
  for (std::size_t i = 0; i < run.delivered.size(); ++i) {
    ASSERT_EQ(run.delivered[i].report, from_report[i]) << "sample " << i << " delivered with its own report";
  }
  EXPECT_LE(run.delivered.front().report, 2u) << "the stream starts at once";
  EXPECT_EQ(run.delivered.front().background, pd::BackgroundState::running);
  EXPECT_EQ(run.stats.reports, c.reports.size());
  EXPECT_EQ(run.stats.rejected, 0u);
  EXPECT_GT(run.reports_before_end, 20u) << "the fetch took a while: reports flowed meanwhile";
  EXPECT_LT(run.reports_before_end, c.reports.size() - 20) << "and ended with reports to spare";

  // (2) Before: the defaults exactly. After: raw * range / 32768 * scale - bias, i.e. the
  // default value (bias 0, scale 1) times scale minus bias, with the config file's numbers.
  const Calibration cal = read_calibration(path_of(rx, "-config.json"));
  std::size_t before = 0, after = 0;
  for (std::size_t i = 0; i < run.delivered.size(); ++i) {
    const Delivered& d = run.delivered[i];
    if (d.background == pd::BackgroundState::running) {
      ++before;
      expect_default_values(d, defaults[i], i);
      continue;
    }
    ++after;
    for (int a = 0; a < 3; ++a) {
      const float acc = defaults[i].acc_mps2[a] * cal.acc_scale[a] - cal.acc_bias[a];
      const float gyr = defaults[i].gyr_radps[a] * cal.gyro_scale[a] - cal.gyro_bias[a];
      ASSERT_NEAR(d.sample.acc_mps2[a], acc, 1e-4f) << "sample " << i << " axis " << a;
      ASSERT_NEAR(d.sample.gyr_radps[a], gyr, 1e-5f) << "sample " << i << " axis " << a;
    }
  }
  EXPECT_GT(before, 20u);
  EXPECT_GT(after, 20u);
  // The config moves the numbers: its bias is far above float noise.
  const Delivered& last = run.delivered.back();
  EXPECT_GT(std::abs(last.sample.acc_mps2.z - defaults.back().acc_mps2.z), 0.05f);
}

}  // namespace

TEST(WatchmanBackground, IndexControllerConfigArrivesWhileTheStreamRuns) {
  REQUIRE_RECEIVER_CAPTURE(kIndex);
  check_background_config(kIndex);
}

TEST(WatchmanBackground, ViveWandConfigArrivesWhileTheStreamRuns) {
  REQUIRE_RECEIVER_CAPTURE(kWand);
  check_background_config(kWand);
}

// (2), straight from the bytes: one real Index IMU event decoded by hand (watchman.hpp layout:
// 0x23 {time_hi, len, time_lo, flags 0x80, time byte, int16 acc[3], int16 gyro[3]}) against
// raw * range / 32768 * scale - bias, the receiver's range reply 01 03 02 (+-8 g, +-2000 deg/s)
// and the captured config's bias and scale.
TEST(WatchmanBackground, IndexSampleAfterTheConfigFollowsTheFormula) {
  REQUIRE_RECEIVER_CAPTURE(kIndex);
  Capture c;
  std::string error;
  ASSERT_TRUE(load(kIndex, c, error)) << error;
  const Replayed run = replay(kIndex, c);
  ASSERT_EQ(run.background, pd::BackgroundState::applied);
  const Calibration cal = read_calibration(path_of(kIndex, "-config.json"));
  std::size_t checked = 0;
  for (const Delivered& d : run.delivered) {
    if (d.background != pd::BackgroundState::applied) continue;
    const std::vector<std::uint8_t>& r = c.reports[d.report];
    if (r[0] != 0x23 || r[2] != 15 || r[4] != 0x80) continue;  // one message: exactly one IMU event
    auto i16 = [&](std::size_t at) { return static_cast<float>(static_cast<std::int16_t>(r[at] | r[at + 1] << 8)); };
    const float acc_k = 8.0f * 9.80665f / 32768.0f;
    const float gyr_k = 2000.0f * std::numbers::pi_v<float> / 180.0f / 32768.0f;
    for (int a = 0; a < 3; ++a) {
      const float acc = i16(6 + 2 * static_cast<std::size_t>(a)) * acc_k * cal.acc_scale[a] - cal.acc_bias[a];
      const float gyr = i16(12 + 2 * static_cast<std::size_t>(a)) * gyr_k * cal.gyro_scale[a] - cal.gyro_bias[a];
      EXPECT_NEAR(d.sample.acc_mps2[a], acc, 2e-4f) << "report " << d.report << " axis " << a;
      EXPECT_NEAR(d.sample.gyr_radps[a], gyr, 2e-5f) << "report " << d.report << " axis " << a;
    }
    if (++checked == 5) break;
  }
  EXPECT_EQ(checked, 5u) << "calibrated single-event reports in the window";
}

// (3) The config never comes: the chunk read stalls for good. The fetch ends at its bound with
// one line that names the step and the bound, the range read before it is still applied, and
// the stream goes on unchanged.
TEST(WatchmanBackground, ConfigThatNeverArrivesEndsAtTheBoundWithOneLine) {
  REQUIRE_RECEIVER_CAPTURE(kIndex);
  Capture c;
  std::string error;
  ASSERT_TRUE(load(kIndex, c, error)) << error;
  c.script->stall_runs.erase(0x11);
  c.script->feature_sequences.erase(0x11);
  c.script->feature_stalls[0x11] = 1'000'000;
  pd::SessionOptions options;
  options.background_budget_ms = 1500;  // the default 10 s would outlast the 3 s window
  const Replayed run = replay(kIndex, c, options);
  const std::vector<pd::ImuSample> defaults = decode_with_defaults(kIndex, c);

  EXPECT_EQ(run.state, pd::SessionState::running);
  EXPECT_EQ(run.background, pd::BackgroundState::gave_up);
  EXPECT_GE(run.background_ended_ns, 1500 * kMs) << "not before the bound";
  EXPECT_LE(run.background_ended_ns, 1500 * kMs + 8 * kMs) << "within one retry pause after it";
  ASSERT_EQ(run.log.size(), 1u);
  EXPECT_EQ(run.log[0].rfind("Valve Index controller (Watchman receiver) (/dev/hidraw7): gave up on background "
                             "step 6/6 'read config chunk (feature 0x11; repeat until its length byte is 0)' "
                             "after 1.5 s: ",
                             0),
            0u)
      << run.log[0];
  EXPECT_NE(run.log[0].find("stalled requests (last: feature report stalled: Broken pipe (scripted)); streaming "
                            "on without it (the 2 replies before it are applied)"),
            std::string::npos)
      << run.log[0];
  EXPECT_EQ(run.requests_total, run.requests_at_end) << "no request after giving up";
  // Bounded backoff: at most one request per 8 ms once the pause has grown.
  EXPECT_LT(run.stats.background_stalls, 260u);
  EXPECT_GT(run.stats.background_stalls, 150u);

  expect_same_stream(run.delivered, defaults);
  for (std::size_t i = 0; i < run.delivered.size(); ++i) expect_default_values(run.delivered[i], defaults[i], i);
  EXPECT_GT(run.delivered.back().report, run.reports_before_end + 50) << "the stream went on after giving up";
}

// (4) The chunks arrive but are malformed: a byte of the zlib stream corrupted, or a chunk whose
// length byte claims more than a chunk holds. One line says what is wrong; the stream goes on
// with the defaults.
TEST(WatchmanBackground, MalformedConfigIsOneClearLineAndTheStreamKeepsItsDefaults) {
  REQUIRE_RECEIVER_CAPTURE(kIndex);
  struct Case {
    const char* what;
    std::size_t chunk;
    std::size_t byte;
    std::uint8_t value;
    const char* error;
  };
  const Case cases[] = {
      {"corrupt zlib data", 10, 20, 0x00, "config zlib stream is corrupt"},
      {"chunk length 63", 3, 1, 63,
       "feature report 6 (id 0x11): config chunk length byte 63 is above 62"},
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(k.what);
    Capture c;
    std::string error;
    ASSERT_TRUE(load(kIndex, c, error)) << error;
    auto& chunk = c.script->feature_sequences[0x11][k.chunk];
    ASSERT_NE(chunk[k.byte], k.value);
    chunk[k.byte] = k.value;
    const Replayed run = replay(kIndex, c);
    const std::vector<pd::ImuSample> defaults = decode_with_defaults(kIndex, c);

    EXPECT_EQ(run.state, pd::SessionState::running);
    EXPECT_EQ(run.background, pd::BackgroundState::refused);
    ASSERT_EQ(run.log.size(), 1u);
    EXPECT_EQ(run.log[0].rfind("Valve Index controller (Watchman receiver) (/dev/hidraw7): the decoder refused what "
                               "the background reads returned (",
                               0),
              0u)
        << run.log[0];
    EXPECT_NE(run.log[0].find(std::string("): ") + k.error + "; streaming on with the start-up configuration"),
              std::string::npos)
        << run.log[0];
    expect_same_stream(run.delivered, defaults);
    for (std::size_t i = 0; i < run.delivered.size(); ++i) expect_default_values(run.delivered[i], defaults[i], i);
    EXPECT_GT(run.delivered.back().report, run.reports_before_end + 20) << "the stream went on after the refusal";
  }
}

// The session side in general (the in-test protocol): background steps are not played by
// start(), each stall pauses 1, 2, 4, 8, 8 ... ms before the next try, and a disconnect
// during them ends the session as a read would.
TEST(WatchmanBackground, BackgroundStepsBackOffAndSeeDisconnects) {
  static constexpr std::array<std::uint8_t, 2> kEnable{0x04, 0x01};
  static constexpr std::array<std::uint8_t, 8> kSlow{0x21};
  static constexpr std::array kSteps{
      pd::ControlStep{pd::ControlKind::send_feature, kEnable, 0, "enable (feature 0x04)"},
      pd::ControlStep{pd::ControlKind::get_feature, kSlow, 0, "slow read (feature 0x21)", true},
  };
  static constexpr pd::DeviceProtocol kProtocol{"slow-imu", kSteps, {}, 0, 0};
  auto script = std::make_shared<pt::TransportScript>();
  script->feature_stalls[0x21] = 6;
  script->feature_replies[0x21] = {0x21, 0x01};
  pd::DeviceIdentity id;
  id.name = "slow-imu";
  pd::SessionDeps deps;
  deps.protocol = &kProtocol;
  auto configs = std::make_shared<std::vector<std::size_t>>();
  struct Quiet final : pd::ImuParser {
    std::shared_ptr<std::vector<std::size_t>> seen;
    pd::ParseStats stats_{};
    pd::ParseError parse(std::span<const std::uint8_t>, pd::ParsedReport& out) noexcept override {
      out.count = 0;
      return pd::ParseError::none;
    }
    void reset() noexcept override {}
    const pd::ParseStats& stats() const noexcept override { return stats_; }
    bool reconfigure(const pd::ParserConfig& config, std::string&) override {
      seen->push_back(config.feature_reports.size());
      return true;
    }
  };
  deps.make_parser = [configs](std::string_view, const pd::ParserConfig&, std::string&) {
    auto p = std::make_unique<Quiet>();
    p->seen = configs;
    return std::unique_ptr<pd::ImuParser>(std::move(p));
  };
  pd::DeviceSession s(std::make_unique<pt::ScriptedTransport>(script, id), deps,
                      pd::SessionOptions{.stall_timeout_ns = 0});
  ASSERT_TRUE(s.start(0)) << s.reason();
  EXPECT_EQ(script->count('G'), 0u);
  Collect sink;
  std::vector<std::int64_t> tries_ms;
  for (std::int64_t t = 0; t < 100 && s.background() == pd::BackgroundState::running; ++t) {
    const std::size_t before = script->count('G');
    s.pump(t * kMs, 0, sink);
    if (script->count('G') > before) tries_ms.push_back(t);
  }
  EXPECT_EQ(tries_ms, (std::vector<std::int64_t>{0, 1, 3, 7, 15, 23, 31})) << "6 stalls, then the answer";
  EXPECT_EQ(s.background(), pd::BackgroundState::applied);
  EXPECT_EQ(*configs, std::vector<std::size_t>{1u}) << "the one reply reached reconfigure()";

  // A receiver unplugged mid-fetch: the session is disconnected, as for a failed read.
  script->feature_stalls[0x21] = 100;
  pd::DeviceSession s2(std::make_unique<pt::ScriptedTransport>(script, id), deps,
                       pd::SessionOptions{.stall_timeout_ns = 0});
  ASSERT_TRUE(s2.start(0));
  s2.pump(0, 0, sink);
  script->disconnected = true;
  EXPECT_EQ(s2.pump(5 * kMs, 0, sink), pd::SessionState::disconnected);
  EXPECT_EQ(s2.reason(), "slow-imu: unplugged");
}
