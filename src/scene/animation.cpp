#include "fieldray/scene/animation.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"

namespace fieldray {

FrameRange parseFrameRange(const std::string& text, int frames) {
  FrameRange r{0, frames - 1};
  if (text.empty()) return r;
  int a = 0, b = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d:%d%c", &a, &b, &tail) == 2) {
    r = {a, b};
  } else if (std::sscanf(text.c_str(), "%d%c", &a, &tail) == 1) {
    r = {a, a};
  } else {
    throw InputError("", "", "--frames expects A:B or A, got \"" + text + "\"");
  }
  if (r.first > r.last)
    throw InputError("", "",
                     "--frames " + text + ": the first frame comes after the last (write " +
                         std::to_string(r.last) + ":" + std::to_string(r.first) + ")");
  if (r.first < 0 || r.last >= frames)
    throw InputError(
        "", "",
        "--frames " + text + " is outside the animation's frames 0:" + std::to_string(frames - 1));
  return r;
}

nlohmann::json interpolateKey(const AnimationDesc::Key& key, double frame) {
  const auto& pts = key.points;
  if (frame <= pts.front().first) return pts.front().second;
  if (frame >= pts.back().first) return pts.back().second;
  std::size_t i = 1;
  while (pts[i].first < frame) ++i;
  const double f = (frame - pts[i - 1].first) / (pts[i].first - pts[i - 1].first);
  const nlohmann::json &a = pts[i - 1].second, &b = pts[i].second;
  if (a.is_number()) return a.get<double>() + f * (b.get<double>() - a.get<double>());
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t c = 0; c < a.size() && c < b.size(); ++c)
    out.push_back(a[c].get<double>() + f * (b[c].get<double>() - a[c].get<double>()));
  return out;
}

SceneDesc frameScene(const nlohmann::json& json, const SceneDesc& desc, int frame) {
  nlohmann::json framed = json;
  for (const AnimationDesc::Key& key : desc.animation.keys) {
    try {
      applyOverride(framed, key.path + "=" + interpolateKey(key, frame).dump());
    } catch (const InputError& e) {
      throw InputError(desc.file, "animation.keys." + key.path, e.message());
    }
  }
  SceneDesc out = parseScene(framed, desc.file);
  out.orbitDegrees = desc.animation.degrees * frame / desc.animation.frames;
  // A file sequence: frame k reads its own file, and its data key (the source's field.file)
  // names that file, so the cache reloads exactly when the file changes.
  const std::string file = sequenceFile(out.field.file, frame);
  if (file != out.field.file) {
    out.field.file = file;
    out.source["field"]["file"] = file;
  }
  return out;
}

std::string sequenceFile(const std::string& path, int frame) {
  const std::filesystem::path p(path);
  std::string name = p.filename().string();
  std::string number = std::to_string(frame);
  const auto hash = name.find('#');
  if (hash != std::string::npos) {
    const auto end = std::min(name.find_first_not_of('#', hash), name.size());
    if (number.size() < end - hash) number.insert(0, end - hash - number.size(), '0');
    name.replace(hash, end - hash, number);
  } else {
    // printf style: %d or %0Nd (N < 10).
    const auto percent = name.find('%');
    if (percent == std::string::npos) return path;
    std::size_t i = percent + 1, width = 0;
    if (i < name.size() && name[i] == '0') ++i;
    if (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i])))
      width = name[i++] - '0';
    if (i >= name.size() || name[i] != 'd') return path;
    if (number.size() < width) number.insert(0, width - number.size(), '0');
    name.replace(percent, i + 1 - percent, number);
  }
  return (p.parent_path() / name).string();
}

std::string frameFileName(const std::string& pattern, int frame, int frames) {
  std::string name = pattern;
  auto first = name.find('#');
  if (first == std::string::npos) {
    const std::filesystem::path p(pattern);
    const int digits = std::max<int>(4, int(std::to_string(frames - 1).size()));
    name = (p.parent_path() /
            (p.stem().string() + "_" + std::string(digits, '#') + p.extension().string()))
               .string();
    first = name.find('#');
  }
  auto last = name.find_first_not_of('#', first);
  if (last == std::string::npos) last = name.size();
  std::string number = std::to_string(frame);
  if (number.size() < last - first) number.insert(0, last - first - number.size(), '0');
  return name.replace(first, last - first, number);
}

}  // namespace fieldray
