// DeviceSession: plays a DeviceProtocol through a HidTransport and feeds the parser.
#include "proprio/drivers/device_session.hpp"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <vector>

#include "proprio/core/clock.hpp"
#include "repeated_reads.hpp"

namespace proprio::drivers {

namespace {

const char* kind_name(ControlKind kind) noexcept {
  switch (kind) {
    case ControlKind::send_feature: return "send feature";
    case ControlKind::get_feature: return "get feature";
    case ControlKind::write_output: return "write output";
    case ControlKind::wait_ms: return "wait";
  }
  return "step";
}

void real_sleep_ms(std::uint32_t ms) {
  timespec ts{static_cast<time_t>(ms / 1000), static_cast<long>(ms % 1000) * 1'000'000L};
  while (nanosleep(&ts, &ts) != 0) {
  }
}

std::string describe(const DeviceIdentity& id) {
  std::string s = id.product.empty() ? id.name : id.product;
  if (!id.path.empty()) s += " (" + id.path + ")";
  return s;
}

std::string seconds(std::int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(ns) * 1e-9);
  return text;
}

constexpr std::int64_t kNsPerMs = 1'000'000;

}  // namespace

const char* to_string(BackgroundState state) noexcept {
  switch (state) {
    case BackgroundState::none: return "none";
    case BackgroundState::running: return "running";
    case BackgroundState::applied: return "applied";
    case BackgroundState::refused: return "refused";
    case BackgroundState::gave_up: return "gave up";
  }
  return "unknown";
}

const char* to_string(SessionState state) noexcept {
  switch (state) {
    case SessionState::idle: return "idle";
    case SessionState::running: return "running";
    case SessionState::failed: return "failed";
    case SessionState::disconnected: return "disconnected";
  }
  return "unknown";
}

DeviceSession::DeviceSession(std::unique_ptr<HidTransport> transport, SessionDeps deps, SessionOptions options)
    : DeviceSession(std::move(transport), nullptr, std::move(deps), options) {}

DeviceSession::DeviceSession(std::unique_ptr<HidTransport> transport, std::unique_ptr<HidTransport> control,
                             SessionDeps deps, SessionOptions options)
    : transport_(std::move(transport)), control_(std::move(control)), deps_(std::move(deps)), options_(options) {
  if (!deps_.make_parser) deps_.make_parser = &drivers::make_parser;
  if (!deps_.sleep_ms) deps_.sleep_ms = &real_sleep_ms;
  if (!deps_.now_ns) deps_.now_ns = &monotonic_now_ns;
  options_.step_attempts = std::max(options_.step_attempts, 1);
  options_.background_retry_initial_ms = std::max<std::uint32_t>(options_.background_retry_initial_ms, 1);
  options_.background_retry_max_ms =
      std::max(options_.background_retry_max_ms, options_.background_retry_initial_ms);
}

const ParseStats* DeviceSession::parser_stats() const noexcept { return parser_ ? &parser_->stats() : nullptr; }

void DeviceSession::sleep(std::uint32_t ms) {
  if (ms > 0) deps_.sleep_ms(ms);
}

void DeviceSession::fail(SessionState state, std::string reason) noexcept {
  state_ = state;
  reason_ = std::move(reason);
}

void DeviceSession::log(const std::string& line) const noexcept {
  if (!deps_.log) return;
  try {
    deps_.log(line);
  } catch (...) {
    // A log that cannot take a line must not take the stream with it.
  }
}

// One try of a request step; `reply` receives what a get_feature returned.
IoResult DeviceSession::request_once(const ControlStep& step, std::vector<std::uint8_t>& reply) {
  IoResult r;
  switch (step.kind) {
    case ControlKind::send_feature: r = requests().send_feature(step.bytes); break;
    case ControlKind::write_output: r = requests().write_output(step.bytes); break;
    case ControlKind::get_feature:
      reply.assign(std::max<std::size_t>(step.bytes.size(), 1), 0);
      reply[0] = step.bytes.empty() ? 0 : step.bytes[0];
      r = requests().get_feature(reply);
      if (r.status == IoStatus::ok) reply.resize(std::min(r.bytes, reply.size()));
      break;
    case ControlKind::wait_ms: break;
  }
  return r;
}

IoResult DeviceSession::attempt(const ControlStep& step, std::vector<std::uint8_t>& reply) {
  IoResult r;
  for (int attempt = 1; attempt <= options_.step_attempts; ++attempt) {
    if (attempt > 1) {
      ++stats_.step_retries;
      sleep(options_.retry_wait_ms);
    }
    r = request_once(step, reply);
    if (r.status == IoStatus::ok || r.status == IoStatus::disconnected) break;
  }
  return r;
}

bool DeviceSession::run_step(const ControlStep& step, std::size_t index, std::size_t count, std::string_view phase,
                             ParserConfig* config) {
  if (step.kind == ControlKind::wait_ms) {
    sleep(step.wait_ms);
    return true;
  }
  std::vector<std::uint8_t> reply;
  IoResult r = attempt(step, reply);
  std::string trouble;  // set when the device answered but the answer is unusable
  if (r.status == IoStatus::ok && step.kind == ControlKind::get_feature && config != nullptr) {
    const detail::RepeatedRead* repeat =
        reply.empty() ? nullptr : detail::find_repeated_read(protocol_->name, reply[0]);
    config->feature_reports.push_back(reply);
    // Multi-reply reads: ask again until the length byte says the data ended.
    for (std::size_t n = 1; repeat != nullptr && reply.size() > repeat->length_byte && reply[repeat->length_byte] != 0;
         ++n) {
      if (n >= repeat->max_replies) {
        trouble = "did not end after " + std::to_string(n) + " replies";
        break;
      }
      r = attempt(step, reply);
      if (r.status != IoStatus::ok) break;
      config->feature_reports.push_back(reply);
    }
  }
  if (r.status == IoStatus::ok && trouble.empty()) return true;

  char where[64];
  std::snprintf(where, sizeof where, "%.*s step %zu/%zu", static_cast<int>(phase.size()), phase.data(), index + 1,
                count);
  const std::string why = step.why.empty() ? std::string(kind_name(step.kind)) : std::string(step.why);
  const char* detail = requests().last_error();
  std::string line = describe(identity()) + ": " + where + " '" + why + "' ";
  if (!trouble.empty()) {
    line += trouble;
  } else if (r.status == IoStatus::disconnected) {
    line += "failed: device disconnected";
  } else {
    line += "failed after " + std::to_string(options_.step_attempts) + " tries";
    if (detail != nullptr && *detail != '\0') line += std::string(": ") + detail;
  }
  fail(r.status == IoStatus::disconnected ? SessionState::disconnected : SessionState::failed, std::move(line));
  return false;
}

// Reads input reports for up to `ms`, keeping those with `reply_id`. A read that times out
// has waited out the rest of the window, so it ends the collection.
void DeviceSession::collect_replies(std::uint32_t ms, std::uint8_t reply_id, ParserConfig& config) {
  const std::int64_t end_ns = deps_.now_ns() + static_cast<std::int64_t>(ms) * 1'000'000;
  for (std::int64_t left_ns = end_ns - deps_.now_ns(); left_ns > 0; left_ns = end_ns - deps_.now_ns()) {
    const int timeout_ms = static_cast<int>(std::max<std::int64_t>(1, left_ns / 1'000'000));
    const IoResult r = requests().read_input(buffer_, timeout_ms);
    if (r.status != IoStatus::ok) break;
    const std::size_t len = std::min(r.bytes, buffer_.size());
    if (len > 0 && buffer_[0] == reply_id) config.feature_reports.emplace_back(buffer_.begin(), buffer_.begin() + len);
  }
}

bool DeviceSession::start(std::int64_t now_ns) {
  if (state_ == SessionState::disconnected) return false;  // needs a new transport
  parser_.reset();
  reason_.clear();
  consecutive_io_errors_ = 0;
  const DeviceIdentity& id = identity();
  protocol_ = deps_.protocol != nullptr ? deps_.protocol : find_protocol(id.name);
  if (protocol_ == nullptr) {
    ++stats_.start_failures;
    fail(SessionState::failed, describe(id) + ": proprio has no start-up sequence for '" + id.name + "'");
    return false;
  }
  config_ = ParserConfig{};
  background_.state = BackgroundState::none;
  ParserConfig& config = config_;
  const std::size_t n = protocol_->startup.size();
  const detail::InputReplies* replies = detail::find_input_replies(protocol_->name);
  for (std::size_t i = 0; i < n; ++i) {
    const ControlStep& step = protocol_->startup[i];
    if (step.background) continue;  // played by pump() once streaming
    if (replies != nullptr && step.kind == ControlKind::wait_ms) {
      collect_replies(step.wait_ms, replies->reply_id, config);  // the wait, spent listening
      continue;
    }
    if (!run_step(step, i, n, "start-up", &config)) {
      ++stats_.start_failures;
      return false;
    }
  }
  if (replies != nullptr) collect_replies(replies->settle_ms, replies->reply_id, config);
  std::string error;
  parser_ = deps_.make_parser(id.name, config, error);
  if (!parser_) {
    ++stats_.start_failures;
    fail(SessionState::failed, describe(id) + ": cannot build the '" + id.name + "' decoder: " +
                                   (error.empty() ? std::string("unknown device name") : error));
    return false;
  }
  ++stats_.starts;
  state_ = SessionState::running;
  stats_.last_report_ns = now_ns;  // the stall timer starts now
  next_keepalive_ns_ = now_ns + static_cast<std::int64_t>(protocol_->keepalive_period_ms) * 1'000'000;
  background_.started_ns = now_ns;
  background_.deadline_ns = now_ns + static_cast<std::int64_t>(options_.background_budget_ms) * kNsPerMs;
  background_.startup_reports = config_.feature_reports.size();
  background_.stalls = 0;
  next_background_step(now_ns, 0);
  return true;
}

std::string DeviceSession::step_name(std::size_t index) const {
  const ControlStep& step = protocol_->startup[index];
  const std::string why = step.why.empty() ? std::string(kind_name(step.kind)) : std::string(step.why);
  return "background step " + std::to_string(index + 1) + "/" + std::to_string(protocol_->startup.size()) + " '" +
         why + "'";
}

// Makes the first background step at or after `from` the current one; past the last one,
// hands everything read to the parser.
void DeviceSession::next_background_step(std::int64_t now_ns, std::size_t from) {
  const auto steps = protocol_->startup;
  Background& b = background_;
  std::size_t i = from;
  while (i < steps.size() && !steps[i].background) ++i;
  b.step = i;
  b.replies = 0;
  b.kept_reports = config_.feature_reports.size();
  b.pause_ms = options_.background_retry_initial_ms;
  b.next_ns = now_ns;
  if (i < steps.size()) {
    if (b.state == BackgroundState::none) b.reply.reserve(kMaxReportBytes);  // no allocation per request
    b.state = BackgroundState::running;
    return;
  }
  if (b.state != BackgroundState::running) return;  // the protocol has no background steps
  std::string error;
  const bool ok = parser_->reconfigure(config_, error);
  b.state = ok ? BackgroundState::applied : BackgroundState::refused;
  const std::string took = seconds(now_ns - b.started_ns) + ", " + std::to_string(b.stalls) + " stalled requests";
  if (ok) {
    log(describe(identity()) + ": background reads done (" + took + "); the decoder now applies them");
  } else {
    log(describe(identity()) + ": the decoder refused what the background reads returned (" + took + "): " + error +
        "; streaming on with the start-up configuration");
  }
}

// Ends the fetch without the current step: the replies of the steps before it still reach
// the parser, so what did arrive (the range before a config that never came) is used.
void DeviceSession::give_up_background(std::int64_t now_ns, const std::string& why) {
  Background& b = background_;
  b.state = BackgroundState::gave_up;
  config_.feature_reports.resize(b.kept_reports);
  std::string line = describe(identity()) + ": gave up on " + step_name(b.step) + " after " +
                     seconds(now_ns - b.started_ns) + ": " + why + "; streaming on without it";
  const std::size_t earlier = b.kept_reports - b.startup_reports;
  if (earlier > 0) {
    std::string error;
    if (parser_->reconfigure(config_, error)) {
      line += " (the " + std::to_string(earlier) + " replies before it are applied)";
    } else {
      line += ", with the start-up configuration (the replies before it were refused: " + error + ")";
    }
  } else {
    line += ", with the start-up configuration";
  }
  log(line);
}

// One background request, when due. False when the device is gone (state disconnected).
bool DeviceSession::background_step(std::int64_t now_ns) {
  Background& b = background_;
  if (now_ns >= b.deadline_ns) {
    const char* detail = requests().last_error();
    std::string why = std::to_string(b.stalls) + " stalled requests";
    if (detail != nullptr && *detail != '\0') why += std::string(" (last: ") + detail + ")";
    give_up_background(now_ns, why);
    return true;
  }
  const ControlStep& step = protocol_->startup[b.step];
  if (step.kind == ControlKind::wait_ms) {
    next_background_step(now_ns, b.step + 1);
    b.next_ns = now_ns + static_cast<std::int64_t>(step.wait_ms) * kNsPerMs;
    return true;
  }
  ++stats_.background_requests;
  const IoResult r = request_once(step, b.reply);
  if (r.status == IoStatus::disconnected) {
    fail(SessionState::disconnected, describe(identity()) + ": unplugged");
    return false;
  }
  if (r.status != IoStatus::ok) {
    // A stall: the device is still fetching. Ask again later, each time a little later.
    ++stats_.background_stalls;
    ++b.stalls;
    b.next_ns = now_ns + static_cast<std::int64_t>(b.pause_ms) * kNsPerMs;
    b.pause_ms = std::min(b.pause_ms * 2, options_.background_retry_max_ms);
    return true;
  }
  b.pause_ms = options_.background_retry_initial_ms;
  b.next_ns = now_ns;
  if (step.kind == ControlKind::get_feature) {
    config_.feature_reports.push_back(b.reply);
    ++b.replies;
    // Multi-reply reads: ask again until the length byte says the data ended.
    const detail::RepeatedRead* repeat =
        b.reply.empty() ? nullptr : detail::find_repeated_read(protocol_->name, b.reply[0]);
    if (repeat != nullptr && b.reply.size() > repeat->length_byte && b.reply[repeat->length_byte] != 0) {
      if (b.replies >= repeat->max_replies) {
        give_up_background(now_ns, "did not end after " + std::to_string(b.replies) + " replies");
      }
      return true;
    }
  }
  next_background_step(now_ns, b.step + 1);
  return true;
}

bool DeviceSession::send_keepalive(std::int64_t now_ns) noexcept {
  const std::int64_t period_ns = static_cast<std::int64_t>(protocol_->keepalive_period_ms) * 1'000'000;
  if (protocol_->keepalive.empty() || period_ns <= 0 || now_ns < next_keepalive_ns_) return true;
  // Next deadline from the schedule, not from now, so the rate does not drift; skip missed ones.
  next_keepalive_ns_ += period_ns * (1 + (now_ns - next_keepalive_ns_) / period_ns);
  try {
    const std::size_t n = protocol_->keepalive.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (!run_step(protocol_->keepalive[i], i, n, "keep-alive", nullptr)) {
        ++stats_.keepalive_failures;
        // A failed keep-alive is not fatal by itself: the stall timer catches a device
        // that stops streaming because of it. A disconnect is final.
        if (state_ != SessionState::disconnected) state_ = SessionState::running;
        return state_ != SessionState::disconnected;
      }
    }
  } catch (...) {
    ++stats_.keepalive_failures;
    return true;
  }
  ++stats_.keepalives;
  return true;
}

SessionState DeviceSession::pump(std::int64_t now_ns, int timeout_ms, SampleSink& sink) noexcept {
  if (state_ != SessionState::running) return state_;
  if (!send_keepalive(now_ns)) return state_;
  if (background_.state == BackgroundState::running && now_ns >= background_.next_ns) {
    try {
      if (!background_step(now_ns)) return state_;
    } catch (...) {
      // Out of memory while keeping replies: drop the fetch, never the stream.
      background_.state = BackgroundState::gave_up;
      log(describe(identity()) + ": background reads stopped: out of memory");
    }
  }
  const IoResult r = transport_->read_input(buffer_, timeout_ms);
  switch (r.status) {
    case IoStatus::ok: {
      consecutive_io_errors_ = 0;
      ++stats_.reports;
      stats_.last_report_ns = now_ns;
      const std::size_t len = std::min(r.bytes, buffer_.size());
      if (parser_->parse(std::span<const std::uint8_t>(buffer_.data(), len), parsed_) != ParseError::none) {
        ++stats_.rejected;
        break;
      }
      stats_.samples += parsed_.count;
      if (parsed_.count > 0 || parsed_.input.valid) sink.on_report(identity(), parsed_, now_ns);
      break;
    }
    case IoStatus::timeout:
      ++stats_.timeouts;
      break;
    case IoStatus::disconnected:
      fail(SessionState::disconnected, describe(identity()) + ": unplugged");
      return state_;
    case IoStatus::error:
      ++stats_.io_errors;
      if (++consecutive_io_errors_ >= options_.max_consecutive_io_errors) {
        const char* detail = transport_->last_error();
        fail(SessionState::failed, describe(identity()) + ": " + std::to_string(consecutive_io_errors_) +
                                       " read errors in a row" +
                                       (detail != nullptr && *detail != '\0' ? std::string(": ") + detail : ""));
        return state_;
      }
      break;
  }
  if (options_.stall_timeout_ns > 0 && now_ns - stats_.last_report_ns > options_.stall_timeout_ns) {
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.1f", static_cast<double>(now_ns - stats_.last_report_ns) * 1e-9);
    fail(SessionState::failed, describe(identity()) + ": no reports for " + secs + " s (stream stalled)");
  }
  return state_;
}

}  // namespace proprio::drivers
