// BVH text -> BvhClip. A small tokenizer: braces are tokens of their own, everything
// else splits on whitespace; the MOTION section is read line by line.
#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>

#include "proprio/drivers/fake/bvh.hpp"

namespace proprio::drivers::fake {

namespace {

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (c == '{' || c == '}') {
      out.push_back({text.substr(i, 1), line});
      ++i;
    } else {
      std::size_t j = i;
      while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != '{' &&
             text[j] != '}')
        ++j;
      out.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

bool to_double(std::string_view s, double& v) {
  // from_chars rejects a leading '+', which some exporters write.
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

std::optional<BvhChannel> channel_from(std::string_view s) {
  if (s.size() != 9) return std::nullopt;  // "Xposition" / "Zrotation"
  const char axis = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  const int a = axis == 'X' ? 0 : axis == 'Y' ? 1 : axis == 'Z' ? 2 : -1;
  if (a < 0) return std::nullopt;
  if (iequals(s.substr(1), "position")) return static_cast<BvhChannel>(a);
  if (iequals(s.substr(1), "rotation")) return static_cast<BvhChannel>(3 + a);
  return std::nullopt;
}

std::string at_line(int line) { return " (line " + std::to_string(line) + ")"; }

}  // namespace

std::optional<BvhClip> parse_bvh(std::string_view text, std::string& error) {
  error.clear();
  const std::size_t motion_at = text.find("MOTION");
  if (motion_at == std::string_view::npos) {
    error = "not a BVH file: no MOTION section";
    return std::nullopt;
  }
  const std::vector<Token> toks = tokenize(text.substr(0, motion_at));
  BvhClip clip;
  std::vector<int> stack;
  std::string pending;
  bool pending_end = false;
  bool have_pending = false;
  for (std::size_t i = 0; i < toks.size(); ++i) {
    const Token& t = toks[i];
    if (iequals(t.text, "ROOT") || iequals(t.text, "JOINT")) {
      if (i + 1 >= toks.size()) {
        error = "BVH joint without a name" + at_line(t.line);
        return std::nullopt;
      }
      pending = std::string(toks[i + 1].text);
      pending_end = false;
      have_pending = true;
      ++i;
    } else if (iequals(t.text, "End")) {
      pending = (stack.empty() ? std::string("root") : clip.joints[static_cast<std::size_t>(stack.back())].name) + "_End";
      pending_end = true;
      have_pending = true;
      ++i;  // "Site"
    } else if (t.text == "{") {
      if (!have_pending) {
        error = "BVH '{' without a ROOT/JOINT/End Site before it" + at_line(t.line);
        return std::nullopt;
      }
      BvhJoint j;
      j.name = pending;
      j.parent = stack.empty() ? -1 : stack.back();
      j.is_end_site = pending_end;
      clip.joints.push_back(std::move(j));
      stack.push_back(static_cast<int>(clip.joints.size() - 1));
      have_pending = false;
    } else if (t.text == "}") {
      if (stack.empty()) {
        error = "BVH has an unmatched '}'" + at_line(t.line);
        return std::nullopt;
      }
      stack.pop_back();
    } else if (iequals(t.text, "OFFSET")) {
      if (stack.empty() || i + 3 >= toks.size()) {
        error = "BVH OFFSET outside a joint or without 3 numbers" + at_line(t.line);
        return std::nullopt;
      }
      glm::dvec3& o = clip.joints[static_cast<std::size_t>(stack.back())].offset;
      for (int k = 0; k < 3; ++k) {
        if (!to_double(toks[i + 1 + static_cast<std::size_t>(k)].text, o[k])) {
          error = "BVH OFFSET value '" + std::string(toks[i + 1 + static_cast<std::size_t>(k)].text) +
                  "' is not a number" + at_line(t.line);
          return std::nullopt;
        }
      }
      i += 3;
    } else if (iequals(t.text, "CHANNELS")) {
      int n = -1;
      if (stack.empty() || i + 1 >= toks.size()) {
        error = "BVH CHANNELS outside a joint" + at_line(t.line);
        return std::nullopt;
      }
      std::from_chars(toks[i + 1].text.data(), toks[i + 1].text.data() + toks[i + 1].text.size(), n);
      if (n < 0 || n > 6 || i + 1 + static_cast<std::size_t>(n) >= toks.size()) {
        error = "BVH CHANNELS count '" + std::string(toks[i + 1].text) + "' must be 0..6" + at_line(t.line);
        return std::nullopt;
      }
      BvhJoint& j = clip.joints[static_cast<std::size_t>(stack.back())];
      j.first_channel = clip.channel_count;
      for (int k = 0; k < n; ++k) {
        const Token& c = toks[i + 2 + static_cast<std::size_t>(k)];
        const auto ch = channel_from(c.text);
        if (!ch) {
          error = "BVH channel '" + std::string(c.text) + "' is not X/Y/Z position/rotation" + at_line(c.line);
          return std::nullopt;
        }
        j.channels.push_back(*ch);
      }
      clip.channel_count += static_cast<std::size_t>(n);
      i += 1 + static_cast<std::size_t>(n);
    }
  }
  if (clip.joints.empty()) {
    error = "BVH HIERARCHY has no joints";
    return std::nullopt;
  }
  if (!stack.empty()) {
    error = "BVH HIERARCHY ends inside joint '" + clip.joints[static_cast<std::size_t>(stack.back())].name + "' (missing '}')";
    return std::nullopt;
  }

  // MOTION: "Frames: N", "Frame Time: dt", then one row of numbers per frame.
  std::istringstream in{std::string(text.substr(motion_at))};
  std::string line;
  std::getline(in, line);  // MOTION
  bool have_time = false;
  for (int k = 0; k < 4 && !have_time && std::getline(in, line); ++k) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string_view key{line.data(), colon};
    std::string_view value{line.data() + colon + 1, line.size() - colon - 1};
    while (!value.empty() && std::isspace(static_cast<unsigned char>(value.front()))) value.remove_prefix(1);
    while (!value.empty() && std::isspace(static_cast<unsigned char>(value.back()))) value.remove_suffix(1);
    if (key.find("ime") != std::string_view::npos) {  // "Frame Time"
      if (!to_double(value, clip.frame_time_s) || !(clip.frame_time_s > 0.0)) {
        error = "BVH 'Frame Time' must be a positive number, got '" + std::string(value) + "'";
        return std::nullopt;
      }
      have_time = true;
    }
  }
  if (!have_time) {
    error = "BVH MOTION section has no 'Frame Time:' line";
    return std::nullopt;
  }
  std::vector<double> row(clip.channel_count);
  while (std::getline(in, line)) {
    std::string_view rest{line};
    std::size_t n = 0;
    bool bad = false;
    while (n < clip.channel_count) {
      while (!rest.empty() && std::isspace(static_cast<unsigned char>(rest.front()))) rest.remove_prefix(1);
      if (rest.empty()) break;
      std::size_t len = 0;
      while (len < rest.size() && !std::isspace(static_cast<unsigned char>(rest[len]))) ++len;
      if (!to_double(rest.substr(0, len), row[n])) {
        bad = true;
        break;
      }
      ++n;
      rest.remove_prefix(len);
    }
    if (bad) {
      error = "BVH motion row " + std::to_string(clip.frame_count() + 1) + " holds a value that is not a number";
      return std::nullopt;
    }
    if (n < clip.channel_count) continue;  // blank or short trailing row: ignored, as bvh_eval.py does
    clip.motion.insert(clip.motion.end(), row.begin(), row.end());
  }
  if (clip.channel_count == 0 || clip.frame_count() == 0) {
    error = "BVH file has no motion frames";
    return std::nullopt;
  }
  return clip;
}

std::optional<BvhClip> load_bvh_file(const std::string& path, std::string& error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = "cannot open BVH file '" + path + "'";
    return std::nullopt;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  auto clip = parse_bvh(ss.str(), error);
  if (!clip) error = path + ": " + error;
  return clip;
}

}  // namespace proprio::drivers::fake
